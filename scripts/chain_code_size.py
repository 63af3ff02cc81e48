#!/usr/bin/env python3
"""Machine code a binary holds for each pendulum chain length N >= 2: the functions whose mangled
names name the chain's last joint (bodies N-2 and N-1) but not a joint of a longer chain's (N-1
and N), summed from `nm -S` (each address once: constructor and destructor aliases share one).
With --modes M, only the chains of double links of M modes (body::SharedModel<M, double>). The
step's per-body and per-joint code is instantiated per index (compile-time offsets), so this grows
with the chain; it also holds the chain's set-up checks (e.g. the assembly check), so it bounds the
step's code from above. docs/performance.md compares it with the L2 cache.

    scripts/chain_code_size.py build/release/bench/step_parts --modes 8 10 20 40 80 200
"""
import subprocess
import sys


def usage() -> int:
    print(__doc__.strip(), file=sys.stderr)
    return 2


def main() -> int:
    args = sys.argv[1:]
    if not args:
        return usage()
    binary, args = args[0], args[1:]
    model = ""
    try:
        if args[:1] == ["--modes"]:
            model, args = f"SharedModelILi{int(args[1])}EdEE", args[2:]
        lengths = [int(a) for a in args]
    except (IndexError, ValueError):
        return usage()
    if not lengths or min(lengths) < 2:
        return usage()
    out = subprocess.run(["nm", "-S", binary], check=True, capture_output=True, text=True).stdout
    symbols = {}  # address -> (size, names)
    for line in out.splitlines():
        f = line.split(maxsplit=3)
        if len(f) == 4 and f[2] in "tTwW":
            size, names = symbols.get(f[0], (int(f[1], 16), []))
            names.append(f[3])
            symbols[f[0]] = (size, names)
    for n in lengths:
        last, longer = f"Li{n - 2}ELi{n - 1}E", f"Li{n - 1}ELi{n}E"
        sizes = [size for size, names in symbols.values()
                 if any(last in s and longer not in s and model in s for s in names)]
        print(f"{n:4d} links: {len(sizes):5d} functions, {sum(sizes) / 1024:7.0f} kB of machine code")
    return 0


if __name__ == "__main__":
    sys.exit(main())
