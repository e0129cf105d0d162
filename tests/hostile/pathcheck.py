"""The independent check of a path ``mrrt plan`` returned: the world read from the command
line and its files here (scenario JSON or YAML, inline grid rows, MovingAI ``.map``, Nav2 YAML
with a PGM or PNG image), the result's pieces sampled densely (lines, quadratic Beziers, arcs as
docs/result-format.md gives them) and every sample checked with numpy against the disks grown by
the robot radius, the blocked cells and the bounds. No code is shared with the core; only the
built-in paper worlds are drawn by it (their disks are data)."""

from __future__ import annotations

import argparse
import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import yaml


class _Yaml12(yaml.CSafeLoader):
    """YAML with YAML 1.2's exponents (``1e-3``) read as numbers."""


_Yaml12.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def parse(path: Path) -> Any:
    text = path.read_text(encoding="utf-8").removeprefix("\ufeff")
    if path.suffix.lower() in (".yaml", ".yml"):
        return yaml.load(text, Loader=_Yaml12)
    return json.loads(text)


def _plan_args(argv: list[str]) -> argparse.Namespace:
    p = argparse.ArgumentParser(add_help=False)
    p.add_argument("command")
    p.add_argument("scenario", nargs="?")
    for flag in ("--start", "--goal"):
        p.add_argument(flag, nargs=2, type=float)
    for flag in ("--robot-radius",):
        p.add_argument(flag, type=float)
    for flag in ("--unknown", "--map", "--world-seed", "--out"):
        p.add_argument(flag)
    args, _ = p.parse_known_args(argv)
    return args


def check_plan(argv: list[str], corpus: Path) -> list[str]:
    """A plan that found a path: the result file it wrote, checked against the world read
    here from the command line and its files."""
    args = _plan_args(argv)
    if args.out is None or not Path(args.out).is_file():
        return []
    if args.out.startswith("/dev/"):
        return []
    result = json.loads(Path(args.out).read_text(encoding="utf-8"))
    world = _world(args, corpus)
    return check_path(result, world)


def _world(args: argparse.Namespace, corpus: Path) -> dict[str, Any]:
    """Bounds, robot radius, inflated disks and blocked cells of what was planned on."""
    if args.scenario is None:
        seed = int(args.world_seed or 0)
        import mrrt

        data = mrrt.Scenario.paper_default(seed=seed, map=args.map or "low_density").to_dict()
        folder = corpus
        cells = None
    else:
        path = Path(args.scenario)
        folder = path.parent
        if path.suffix.lower() == ".map" or _is_nav2(path):
            cells = _read_map(path, args.unknown == "free")
            data = {"bounds": cells["bounds"], "robot": {}}
        else:
            data = parse(path)
            cells = None
    rr = (data.get("robot") or {}).get("radius", 0.2)
    if args.robot_radius is not None:
        rr = args.robot_radius
    disks = []
    obstacles = data.get("obstacles") or []
    for o in obstacles:
        if isinstance(o, dict):
            disks.append((*o["center"], o["radius"] + rr))
        else:
            disks.append((o[0], o[1], o[2] + rr))
    for key, default in (("static_nodes", 0.1), ("mobile_nodes", 0.2)):
        nodes = data.get(key) or {}
        r = nodes.get("radius")
        for p in nodes.get("positions") or []:
            disks.append((p[0], p[1], (default if r is None else r) + rr))
    grid = data.get("grid")
    if grid:
        if grid.get("rows") is not None:
            cells = _cells_from_rows(
                grid["rows"], grid.get("resolution") or 1.0, grid.get("origin") or [0.0, 0.0]
            )
        else:
            cells = _read_map(folder / grid["file"], grid.get("unknown") == "free")
    return {
        "bounds": [float(b) for b in data["bounds"]],
        "rr": float(rr),
        "disks": np.array(disks, dtype=float).reshape(-1, 3),
        "cells": cells,
        "start": args.start or data.get("start"),
        "goal": args.goal or data.get("goal"),
    }


def _is_nav2(path: Path) -> bool:
    if path.suffix.lower() not in (".yaml", ".yml"):
        return False
    data = parse(path)
    return isinstance(data, dict) and "image" in data and "format" not in data


def _cells_from_rows(rows: list[str], res: float, origin: list[float]) -> dict[str, Any]:
    blocked = np.array([[ch == "#" for ch in row] for row in rows], dtype=bool)
    return _cells(blocked, float(res), (float(origin[0]), float(origin[1])))


def _cells(blocked: np.ndarray, res: float, origin: tuple[float, float]) -> dict[str, Any]:
    h, w = blocked.shape
    ox, oy = origin
    return {
        "blocked": blocked,
        "res": res,
        "origin": origin,
        "bounds": [ox, oy, ox + w * res, oy + h * res],
    }


def _read_map(path: Path, unknown_free: bool) -> dict[str, Any]:
    """A MovingAI ``.map`` (``@ O T W`` blocked) or a Nav2 map with a PGM or PNG image, read
    by map_server's rule: occupancy ``1 - shade`` (``shade`` with ``negate``), occupied above
    ``occupied_thresh``, free below ``free_thresh``, unknown between."""
    if path.suffix.lower() == ".map":
        lines = path.read_text(encoding="utf-8").splitlines()
        h = int(lines[1].split()[1])
        rows = [line.rstrip("\r") for line in lines[4 : 4 + h]]
        blocked = np.array([[ch in "@OTW" for ch in row] for row in rows], dtype=bool)
        return _cells(blocked, 1.0, (0.0, 0.0))
    meta = parse(path)
    from PIL import Image

    with Image.open(path.parent / meta["image"]) as image:
        mode = image.mode
        grey = np.asarray(image.convert("I") if mode in ("I", "I;16") else image.convert("L"))
        maxval = 65535.0 if mode.startswith("I") else 255.0
    shade = grey.astype(float) / maxval
    occ = shade if int(meta["negate"]) else 1.0 - shade
    kind = meta.get("mode", "trinary")
    if kind == "raw":
        value = np.round(shade * 255.0)
        occupied, unknown = value == 100, value > 100
    else:
        occupied = occ > float(meta["occupied_thresh"])
        unknown = (
            np.zeros_like(occupied)
            if kind == "scale"
            else ~occupied & ~(occ < float(meta["free_thresh"]))
        )
    blocked = occupied | (unknown & (not unknown_free))
    return _cells(
        blocked, float(meta["resolution"]), (float(meta["origin"][0]), float(meta["origin"][1]))
    )


def _samples(piece: dict[str, Any]) -> np.ndarray:
    """Points along one piece (a line, a quadratic Bezier, an arc), a centimetre apart or
    20,000 in all."""
    if piece["type"] == "arc":
        cx, cy = piece["center"]
        r, a0, a1 = piece["radius"], piece["start_angle"], piece["end_angle"]
        n = int(min(max(math.ceil(abs(a1 - a0) * r / 0.01), 32), 20_000))
        a = np.linspace(a0, a1, n + 1)
        return np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)])
    p = np.asarray(piece["points"], dtype=float)
    span = float(np.sum(np.hypot(*np.diff(p, axis=0).T)))
    n = int(min(max(math.ceil(span / 0.01), 32), 20_000)) if math.isfinite(span) else 20_000
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    if piece["type"] == "line":
        assert len(p) == 2, piece
        return (1.0 - t) * p[0] + t * p[1]
    assert piece["type"] == "quad_bezier" and len(p) == 3, piece
    return (1.0 - t) ** 2 * p[0] + 2.0 * (1.0 - t) * t * p[1] + t**2 * p[2]


def check_path(result: dict[str, Any], world: dict[str, Any]) -> list[str]:
    """Every sample of the result's pieces inside the bounds shrunk by the robot radius and
    outside every inflated disk and grown cell (minus 1e-9 m, or 1e-12 of the world's size); the
    pieces joined, from the start to the goal."""
    pieces = result.get("pieces") or []
    if result.get("status") != "exact" or not pieces:
        return ["exit 0 but the result has no path"]
    x0, y0, x1, y1 = world["bounds"]
    rr = world["rr"]
    scale = max(1.0, *(abs(v) for v in world["bounds"]))
    tol = max(1e-9, 1e-12 * scale)  # 1e-9 m, or what the coordinates can resolve
    problems = []
    chunks = [_samples(p) for p in pieces]
    for k in range(1, len(chunks)):
        if np.hypot(*(chunks[k][0] - chunks[k - 1][-1])) > tol:
            problems.append(f"pieces[{k}] does not start where pieces[{k - 1}] ends")
    for name, end, at in (
        ("start", world["start"], chunks[0][0]),
        ("goal", world["goal"], chunks[-1][-1]),
    ):
        if end is not None and np.hypot(*(np.asarray(end[:2], dtype=float) - at)) > tol:
            problems.append(f"the path does not reach the {name} {end}: {at.tolist()}")
    pts = np.concatenate(chunks)
    if not np.isfinite(pts).all():
        return [*problems, "the path holds a non-finite point"]
    out = (pts[:, 0] < x0 + rr - tol) | (pts[:, 0] > x1 - rr + tol)
    out |= (pts[:, 1] < y0 + rr - tol) | (pts[:, 1] > y1 - rr + tol)
    if out.any():
        problems.append(f"{int(out.sum())} samples outside the bounds, e.g. {pts[out][0].tolist()}")
    disks = world["disks"]
    if len(disks):
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        near = disks[
            (disks[:, 0] + disks[:, 2] >= lo[0])
            & (disks[:, 0] - disks[:, 2] <= hi[0])
            & (disks[:, 1] + disks[:, 2] >= lo[1])
            & (disks[:, 1] - disks[:, 2] <= hi[1])
        ]
        for chunk in np.array_split(pts, max(1, len(pts) // 2000)):
            if not len(near):
                break
            gap = (
                np.hypot(chunk[:, None, 0] - near[None, :, 0], chunk[:, None, 1] - near[None, :, 1])
                - near[None, :, 2]
            )
            bad = gap < -tol
            if bad.any():
                i, j = np.argwhere(bad)[0]
                problems.append(
                    f"a sample {chunk[i].tolist()} is {-gap[i, j]:.3g} m inside the disk "
                    f"{near[j].tolist()} (centre, radius grown by the robot's)"
                )
                break
    if world["cells"] is not None:
        problems += _check_cells(pts, world["cells"], rr, tol)
    return problems


def _check_cells(pts: np.ndarray, cells: dict[str, Any], rr: float, tol: float) -> list[str]:
    """Signed distance from each sample to each blocked cell near it (a cell's square; negative
    inside) at least the robot radius."""
    blocked, res = cells["blocked"], cells["res"]
    ox, oy = cells["origin"]
    h, w = blocked.shape
    # Cell indices, clipped first: a sample far from the grid would overflow an int64.
    col = np.clip(np.floor((pts[:, 0] - ox) / res), -1, w).astype(np.int64)
    row_up = np.clip(np.floor((pts[:, 1] - oy) / res), -1, h).astype(np.int64)
    reach = math.ceil(rr / res) + 1
    worst = math.inf
    where = None
    for dc in range(-reach, reach + 1):
        for dr in range(-reach, reach + 1):
            c, ru = col + dc, row_up + dr
            inside = (c >= 0) & (c < w) & (ru >= 0) & (ru < h)
            hit = np.zeros(len(pts), dtype=bool)
            hit[inside] = blocked[h - 1 - ru[inside], c[inside]]
            if not hit.any():
                continue
            cx = ox + (c[hit] + 0.5) * res
            cy = oy + (ru[hit] + 0.5) * res
            dx = np.abs(pts[hit, 0] - cx) - res / 2
            dy = np.abs(pts[hit, 1] - cy) - res / 2
            outside = np.hypot(np.maximum(dx, 0), np.maximum(dy, 0))
            signed = np.where((dx <= 0) & (dy <= 0), np.maximum(dx, dy), outside)
            k = int(np.argmin(signed))
            if signed[k] < worst:
                worst, where = float(signed[k]), pts[hit][k]
    if worst < rr - tol:
        assert where is not None
        return [
            f"a sample {where.tolist()} is {worst:.3g} m from a blocked cell, nearer than "
            f"the robot radius {rr}"
        ]
    return []
