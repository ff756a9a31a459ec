"""Bounded fuzzing of libfast's turbine-model reader: structured mutations of real model texts (lines
dropped, repeated, swapped or truncated; numbers replaced by extremes, NaN, garbage; bytes flipped),
each fed to lf_create, which must answer LF_OK or LF_ERR_MODEL with a message and never crash. Run
it against the sanitizer build to catch memory errors (see .ci/run):

    python tests/fuzz/mutate_model.py MODEL [--seconds 60] [--seed 1]
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from make_corpus import SMALL  # noqa: E402

from orcawind.libfast import ffi_lib  # noqa: E402

NUMBERS = ["0", "-0", "1e308", "-1e308", "1e-320", "nan", "inf", "-inf", "1e", "0x10", "999999999999", "-1", "3.5"]


def mutate(text: str, rng: random.Random) -> bytes:
    lines = text.splitlines()
    for _ in range(rng.randint(1, 4)):
        kind = rng.randrange(7)
        i = rng.randrange(len(lines)) if lines else 0
        if not lines:
            break
        if kind == 0:
            del lines[i]
        elif kind == 1:
            lines.insert(i, lines[rng.randrange(len(lines))])
        elif kind == 2:
            j = rng.randrange(len(lines))
            lines[i], lines[j] = lines[j], lines[i]
        elif kind == 3:
            tokens = lines[i].split()
            if tokens:
                tokens[rng.randrange(len(tokens))] = rng.choice(NUMBERS)
                lines[i] = " ".join(tokens)
        elif kind == 4:
            lines = lines[: rng.randrange(len(lines) + 1)]
        elif kind == 5:
            lines[i] = lines[i][: rng.randrange(len(lines[i]) + 1)]
        else:
            tokens = lines[i].split()
            if tokens:
                tokens.insert(rng.randrange(len(tokens) + 1), rng.choice(NUMBERS))
                lines[i] = " ".join(tokens)
    data = bytearray("\n".join(lines).encode())
    for _ in range(rng.choice([0, 0, 0, 1, 3])):
        if data:
            data[rng.randrange(len(data))] = rng.randrange(256)
    return bytes(data)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model", nargs="?", help="a model file to mutate as well as the built-in small one")
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    ffi, lib = ffi_lib()
    seeds = [SMALL] + ([Path(args.model).read_text()] if args.model else [])
    handle, error = ffi.new("lf_turbine **"), ffi.new("char[512]")
    rng = random.Random(args.seed)
    runs = accepted = 0
    start = time.perf_counter()
    while time.perf_counter() - start < args.seconds:
        data = mutate(seeds[-1] if rng.random() < 0.02 else seeds[0], rng)  # the big model is slow to read
        status = lib.lf_create(data, len(data), handle, error, len(error))
        runs += 1
        if status == 0:
            accepted += 1
            lib.lf_destroy(handle[0])
        elif status != 2 or not ffi.string(error):
            print(f"run {runs}: lf_create returned {status} with message {ffi.string(error)!r} for {data!r}")
            return 1
    print(
        f"fuzzed the turbine-model reader: {runs} inputs in {args.seconds:g} s, {accepted} accepted, "
        f"{runs - accepted} refused with a message, 0 crashes"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
