#!/usr/bin/env python3
"""Convert a text (`g`) AMPL .nl file into the binary (`b`) encoding.

Pyomo writes only text .nl files, so the binary test fixtures of ocp-nlp are made with this
converter. It follows D. M. Gay, "Writing .nl Files" (2005) and the AMPL Solver Library's
reader: the ten header lines stay text (with `g` replaced by `b` and the `arith` field of line 6
set to 1, little-endian IEEE); in the body every item loses its line structure: segment and
expression keys are single bytes, integers 4-byte little-endian, `s` constants 2 bytes, reals
8-byte IEEE doubles, names a 4-byte length and the bytes.

Usage: nl_text_to_binary.py IN.nl OUT.nl
"""
import struct
import sys


def strip(line):
    return line.split("#", 1)[0].strip()


def convert(text):
    lines = text.split("\n")
    head = lines[:10]
    body = [strip(l) for l in lines[10:]]
    # Line 1: 'g' -> 'b'. Line 6: arith = 1.
    if not head[0].startswith("g"):
        raise ValueError("not a text .nl file")
    head[0] = "b" + head[0][1:]
    f6 = strip(head[5]).split()
    while len(f6) < 4:
        f6.append("0")
    f6[2] = "1"
    head[5] = " " + " ".join(f6)
    out = bytearray(("\n".join(head) + "\n").encode())
    nvars, ncons = (int(t) for t in strip(head[1]).split()[:2])
    i32 = lambda v: struct.pack("<i", int(v))
    f64 = lambda v: struct.pack("<d", float(v))
    it = iter([l for l in body if l != ""])
    for line in it:
        key, rest = line[0], line[1:].split()
        out += key.encode()
        if key in "CL":
            out += i32(rest[0])
        elif key == "O":
            out += i32(rest[0]) + i32(rest[1])
        elif key == "V":
            out += i32(rest[0]) + i32(rest[1]) + i32(rest[2])
            for _ in range(int(rest[1])):
                j, c = next(it).split()
                out += i32(j) + f64(c)
        elif key in "JG":
            out += i32(rest[0]) + i32(rest[1])
            for _ in range(int(rest[1])):
                j, c = next(it).split()
                out += i32(j) + f64(c)
        elif key in "br":
            for _ in range(nvars if key == "b" else ncons):
                t = next(it).split()
                out += t[0].encode()
                if t[0] == "5":
                    out += i32(t[1]) + i32(t[2])
                else:
                    out += b"".join(f64(v) for v in t[1:])
        elif key in "kK":
            out += i32(rest[0])
            for _ in range(int(rest[0])):
                out += i32(next(it))
        elif key in "xd":
            out += i32(rest[0])
            for _ in range(int(rest[0])):
                j, v = next(it).split()
                out += i32(j) + f64(v)
        elif key == "S":
            kind, n, name = int(rest[0]), int(rest[1]), rest[2]
            out += i32(kind) + i32(n) + i32(len(name)) + name.encode()
            for _ in range(n):
                j, v = next(it).split()
                out += i32(j) + (f64(v) if kind & 4 else i32(v))
        elif key == "o":
            out += i32(rest[0] if rest else line[1:])
        elif key == "n":
            out += f64(line[1:])
        elif key == "s":
            out += struct.pack("<h", int(line[1:]))
        elif key == "l":
            out += i32(line[1:])
        elif key == "v":
            out += i32(line[1:])
        elif key.isdigit() or key == "-":
            # An argument count (after o11, o12, o54, o70, o71, ...): a bare integer.
            del out[-1]
            out += i32(line)
        else:
            raise ValueError(f"cannot convert line {line!r}")
    return bytes(out)


if __name__ == "__main__":
    src, dst = sys.argv[1], sys.argv[2]
    with open(src) as f:
        data = convert(f.read())
    with open(dst, "wb") as f:
        f.write(data)
