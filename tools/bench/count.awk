# Counts the instructions executed between bench_tick_begin and
# bench_tick_end in a QEMU trace made with "-d in_asm,nochain,exec":
# in_asm lists each translation block once ("IN: symbol" then one line per
# guest instruction), exec logs every execution of a block.  A block's
# instruction count times its executions gives an exact count, much faster
# than single-stepping.  Prints one count per tick.
/^IN: / {
    inblk = 1
    pc = ""
    next
}
inblk && /^0x[0-9a-f]+: / {
    addr = substr($1, 1, length($1) - 1)
    if (pc == "") {
        pc = addr
        len[pc] = 0
    }
    len[pc]++
    next
}
inblk && !/^0x/ {
    inblk = 0
}
/^Trace / {
    split($0, f, "[][/]")
    tbpc = "0x" f[3]
    sym = $NF
    if (sym == "bench_tick_end") {
        if (counting) print n
        counting = 0
    } else if (sym == "bench_tick_begin") {
        counting = 1
        n = 0
    } else if (counting) {
        if (!(tbpc in len)) {
            print "count.awk: no block at " tbpc > "/dev/stderr"
            exit 1
        }
        n += len[tbpc]
    }
}
