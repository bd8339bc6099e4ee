/*
 * mps2_an386.ld - memory map of the Arm MPS2+ AN386 (Cortex-M4F) as QEMU's
 * `-M mps2-an386` models it: 4 MiB of SSRAM at 0x00000000 that the core
 * boots from, and 4 MiB of SSRAM at 0x20000000.
 *
 * Everything (vectors, code, constants, initialised data, bss, heap) goes
 * in the block at 0: QEMU loads the ELF segments in place, so .data needs
 * no copy from a load address and the reset handler stays minimal.  The
 * main stack starts at the top of the 0x20000000 block (vector 0), far from
 * the heap.  newlib's crt0 (rdimon) then asks the debugger through
 * SYS_HEAPINFO and moves sp to the stack base it reports, if any: QEMU 7.2
 * reports 0x22000000, the top of the AN386's PSRAM at 0x21000000.  Either
 * way the stack is in RAM above 0x20000000, away from code and heap.
 * On a real part with flash at 0, .data would get an AT> load region and
 * a copy loop in the reset handler; nothing else here would change.
 */
ENTRY(dmm_cm4_reset)

MEMORY
{
    CODE (rwx) : ORIGIN = 0x00000000, LENGTH = 4M
    RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* Initial main stack pointer (vector 0) and newlib's __stack. */
__stack = ORIGIN(RAM) + LENGTH(RAM);
__stack_top = __stack;

SECTIONS
{
    .vectors 0x00000000 :
    {
        KEEP(*(.vectors))
    } > CODE

    .text :
    {
        *(.text .text.*)
        KEEP(*(.init))
        KEEP(*(.fini))
        *(.glue_7 .glue_7t .vfp11_veneer .v4_bx)
    } > CODE

    .rodata :
    {
        *(.rodata .rodata.*)
    } > CODE

    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > CODE
    .ARM.exidx :
    {
        __exidx_start = .;
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
        __exidx_end = .;
    } > CODE

    .preinit_array :
    {
        PROVIDE_HIDDEN(__preinit_array_start = .);
        KEEP(*(.preinit_array))
        PROVIDE_HIDDEN(__preinit_array_end = .);
    } > CODE
    .init_array :
    {
        PROVIDE_HIDDEN(__init_array_start = .);
        KEEP(*(SORT(.init_array.*)))
        KEEP(*(.init_array))
        PROVIDE_HIDDEN(__init_array_end = .);
    } > CODE
    .fini_array :
    {
        PROVIDE_HIDDEN(__fini_array_start = .);
        KEEP(*(SORT(.fini_array.*)))
        KEEP(*(.fini_array))
        PROVIDE_HIDDEN(__fini_array_end = .);
    } > CODE

    .data :
    {
        . = ALIGN(4);
        *(.data .data.*)
        . = ALIGN(4);
    } > CODE

    .bss (NOLOAD) :
    {
        . = ALIGN(4);
        __bss_start__ = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(4);
        __bss_end__ = .;
    } > CODE

    /* The heap (newlib's sbrk, used by stdio buffers) grows from here. */
    . = ALIGN(8);
    __end__ = .;
    end = .;
}
