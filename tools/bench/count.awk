# Counts the instructions executed between bench_tick_begin and
# bench_tick_end in a QEMU trace made with "-d in_asm,nochain,exec":
# in_asm lists each translation block once ("IN: symbol" then one line per
# guest instruction: address, its halfwords, the disassembly), exec logs
# every execution of a block.  A block's instruction count times its
# executions gives an exact count, much faster than single-stepping.
#
# And an estimate of the cycles (docs/benchmarks.md, "Cycles"): the
# Cortex-M4 Technical Reference Manual's timings of each instruction
# (r0p1, table 3-1; the FPU's table 7-1), zero wait states:
#   1 by default (ALU, MUL, VADD/VSUB/VMUL/VNEG/VABS/VMOV/VCMP/VCVT, IT);
#   MLA/MLS 2; SDIV/UDIV 12 (the manual's 2-12, at its worst);
#   VMLA/VMLS/VNMLA/VNMLS and the fused VFMA/VFMS/VFNMA/VFNMS 3;
#   VDIV, VSQRT 14;
#   LDR/STR/VLDR/VSTR (single) 2, or 1 right after another load or store
#     of the same block (the manual's pipelining of neighbours);
#   LDRD/STRD 3; LDM/STM/PUSH/POP/VLDM/VSTM/VPUSH/VPOP 1 + N words;
#   a branch (B, BL, BX, BLX, CBZ/CBNZ, a POP or LDR of pc) 1 + P when
#     taken, P = BENCH_P (2, the middle of the manual's 1-3), 1 when a
#     conditional one is not taken (the next block starts where it
#     falls through); TBB/TBH 2 + P.
# Left out: wait states of flash or RAM, bus contention, the write
# buffer, a branch folded into an IT, and P's dependence on alignment.
# Prints one line per tick: instructions, estimated cycles, taken branches.
BEGIN { if (P == "") P = 2 }

function hex(s,   i, v) {
    v = 0
    s = tolower(s)
    sub(/^0x/, "", s)
    for (i = 1; i <= length(s); i++) v = v * 16 + index("0123456789abcdef", substr(s, i, 1)) - 1
    return v
}

function words(ops,   s, n, i, k, a, b, parts) {
    s = ops
    sub(/.*\{/, "", s)
    sub(/\}.*/, "", s)
    n = split(s, parts, /, */)
    k = 0
    for (i = 1; i <= n; i++) {
        if (parts[i] ~ /-/) {
            split(parts[i], a, "-")
            b = substr(a[2], 2) - substr(a[1], 2) + 1
            k += (a[1] ~ /^d/) ? 2 * b : b
        } else {
            k += (parts[i] ~ /^d[0-9]/) ? 2 : 1
        }
    }
    return k
}

# Cycles of one instruction other than the branch cost; sets isbr, iscond.
function cost(mn, ops,   base) {
    isbr = 0
    iscond = 0
    lsu = 0
    base = mn
    sub(/\..*$/, "", base)
    if (base ~ /^(vfma|vfms|vfnma|vfnms|vmla|vmls|vnmla|vnmls)$/) return 3
    if (base ~ /^(vdiv|vsqrt)$/) return 14
    if (base ~ /^(vldm|vstm|vpush|vpop)/) return 1 + words(ops)
    if (base ~ /^(ldm|stm|push|pop)/) {
        if (base ~ /^(ldm|pop)/ && ops ~ /pc/) { isbr = 1 }
        return 1 + words(ops)
    }
    if (base ~ /^(ldrd|strd)/) return 3
    if (base ~ /^(ldr|str|vldr|vstr)/) {
        lsu = 1
        if (base ~ /^ldr/ && ops ~ /^pc,/) isbr = 1
        return 0 # 1 or 2, by the neighbour rule
    }
    if (base ~ /^(mla|mls)$/) return 2
    if (base ~ /^(sdiv|udiv)$/) return 12
    if (base ~ /^(tbb|tbh)$/) { isbr = 1; return 2 }
    if (base ~ /^(cbz|cbnz)$/) { isbr = 1; iscond = 1; return 0 }
    if (base ~ /^(bl|blx|bx|b)$/) { isbr = 1; return 0 }
    if (base ~ /^b(eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le)$/) { isbr = 1; iscond = 1; return 0 }
    if (base ~ /^mov/ && ops ~ /^pc,/) { isbr = 1; return 0 }
    return 1
}

/^IN: / {
    inblk = 1
    pc = ""
    prevlsu = 0
    next
}
inblk && /^0x[0-9a-f]+: / {
    addr = substr($1, 1, length($1) - 1)
    # halfwords: one or two 4-digit groups before the mnemonic
    size = ($3 ~ /^[0-9a-f][0-9a-f][0-9a-f][0-9a-f]$/) ? 4 : 2
    mi = (size == 4) ? 4 : 3
    mn = $mi
    ops = ""
    for (i = mi + 1; i <= NF; i++) ops = ops (ops == "" ? "" : " ") $i
    if (pc == "") {
        pc = addr
        len[pc] = 0
        cyc[pc] = 0
    }
    len[pc]++
    c = cost(mn, ops)
    if (lsu) c = prevlsu ? 1 : 2
    prevlsu = lsu
    cyc[pc] += c
    br[pc] = isbr
    cond[pc] = iscond
    fall[pc] = sprintf("%08x", hex(addr) + size)
    next
}
inblk && !/^0x/ {
    inblk = 0
}
/^Trace / {
    split($0, f, "[][/]")
    tbpc = "0x" f[3]
    sym = $NF
    # the branch that ended the block before: taken unless it fell through
    if (counting && last != "" && br[last]) {
        if (cond[last] && f[3] == fall[last]) {
            n_cyc += 1
        } else {
            n_cyc += 1 + P
            n_taken++
        }
    }
    last = ""
    if (sym == "bench_tick_end") {
        if (counting) print n, n_cyc, n_taken
        counting = 0
    } else if (sym == "bench_tick_begin") {
        counting = 1
        n = 0
        n_cyc = 0
        n_taken = 0
    } else if (counting) {
        if (!(tbpc in len)) {
            print "count.awk: no block at " tbpc > "/dev/stderr"
            exit 1
        }
        n += len[tbpc]
        n_cyc += cyc[tbpc]
        last = tbpc
    }
}
