#!/usr/bin/env python3
"""Writes mini.obj + mini.mtl: a small campus-like test world for render/ tests
(walls around a lobby and two rooms, a few desks). Run from this folder; the
output is committed, this script documents how it was made."""

boxes = []  # (material, cx, cy, sx, sy, height)
T, H = 0.15, 1.2

def room(x0, y0, x1, y1, door_side, door_at, door_w=1.2):
    # Four walls; the door is a gap in one of them, centred at door_at along it.
    walls = {"s": (x0, y0, x1, y0), "n": (x0, y1, x1, y1), "w": (x0, y0, x0, y1), "e": (x1, y0, x1, y1)}
    for side, (ax, ay, bx, by) in walls.items():
        horizontal = ay == by
        lo, hi = (ax, bx) if horizontal else (ay, by)
        spans = [(lo, hi)] if side != door_side else [(lo, door_at - door_w / 2), (door_at + door_w / 2, hi)]
        for a, b in spans:
            if horizontal:
                boxes.append(("wall", (a + b) / 2, ay, b - a + T, T, H))
            else:
                boxes.append(("wall", ax, (a + b) / 2, T, b - a + T, H))

room(-3, -3, 3, 3, "e", 0.0)           # lobby around wp0 (0, 0)
room(5, 3, 11, 9, "s", 8.0)            # room 1 around wp1 (8, 6)
room(17, 3, 23, 9, "s", 20.0)          # room 2 around wp2 (20, 6)
for x in (6.5, 9.5):
    boxes.append(("desk", x, 7.5, 1.2, 0.6, 0.75))
for x in (18.5, 21.5):
    boxes.append(("desk", x, 7.5, 1.2, 0.6, 0.75))

with open("mini.mtl", "w") as mtl:
    mtl.write("newmtl wall\nKd 0.55 0.57 0.62\nnewmtl desk\nKd 0.55 0.36 0.18\n")
with open("mini.obj", "w") as obj:
    obj.write("mtllib mini.mtl\n")
    n = 0
    for material, cx, cy, sx, sy, h in boxes:
        obj.write(f"usemtl {material}\n")
        for z in (0, h):
            for dx, dy in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                obj.write(f"v {cx + dx * sx / 2:.3f} {cy + dy * sy / 2:.3f} {z:.3f}\n")
        faces = [(1, 4, 3, 2), (5, 6, 7, 8), (1, 2, 6, 5), (2, 3, 7, 6), (3, 4, 8, 7), (4, 1, 5, 8)]
        for f in faces:
            obj.write("f " + " ".join(str(n + i) for i in f) + "\n")
        n += 8
