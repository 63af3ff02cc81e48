#!/usr/bin/env python3
"""Machine code a binary holds for each pendulum chain length: the functions whose mangled names
name the chain's last joint (bodies N-2 and N-1) but not a joint of a longer chain's (N-1 and N),
summed from `nm -S`; with --modes M only the chains of links with M modes (a shared link model,
body::SharedModel<M>). The step's per-body and per-joint code is instantiated per index (compile-time
offsets), so this grows with the chain; docs/performance.md compares it with the L2 cache.

    scripts/chain_code_size.py build/release/bench/step_parts --modes 8 10 20 40 80 200
"""
import subprocess
import sys


def main() -> int:
    if len(sys.argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    binary, args = sys.argv[1], sys.argv[2:]
    model = ""
    if args[:1] == ["--modes"] and len(args) > 2:
        model, args = f"SharedModelILi{int(args[1])}E", args[2:]
    lengths = [int(a) for a in args]
    out = subprocess.run(["nm", "-S", binary], check=True, capture_output=True, text=True).stdout
    symbols = []
    for line in out.splitlines():
        f = line.split(maxsplit=3)
        if len(f) == 4 and f[2] in "tTwW":
            symbols.append((int(f[1], 16), f[3]))
    for n in lengths:
        last, longer = f"Li{n - 2}ELi{n - 1}E", f"Li{n - 1}ELi{n}E"
        sizes = [s for s, name in symbols if last in name and longer not in name and model in name]
        print(f"{n:4d} links: {len(sizes):5d} functions, {sum(sizes) / 1024:7.0f} kB of machine code")
    return 0


if __name__ == "__main__":
    sys.exit(main())
