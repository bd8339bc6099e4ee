/* The example's C side: runs the appendix-B muscle through the C++ unit
 * and prints its force after 40 ticks (exit 1 on a failure). */
#include <stdio.h>

float example_run(unsigned ticks);

int main(void)
{
    float f = example_run(40u);
    printf("muscle_force %.9g\n", (double)f);
    return f > 0.0f ? 0 : 1;
}
