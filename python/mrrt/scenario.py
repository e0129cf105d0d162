"""Scenarios: the planning problem, validated by the core on construction.

A :class:`Scenario` keeps the normalised dict of its file and, from its first plan or query
on, the core's built world, which every later plan, post-processing step and
:meth:`Scenario.world_info` reuses. :func:`as_scenario` and :func:`scenario_dict` take the
forms every function accepts (a :class:`Scenario`, a scenario dict or a file path).
"""

from __future__ import annotations

import copy
import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from . import _core
from . import io as _io
from ._convert import PathLike, scenario_fields
from ._core import ScenarioError

SCENARIO_FORMAT = "mrrt-scenario/1"


class Scenario:
    """A planning problem: workspace bounds, circular obstacles, static and mobile sensor
    nodes (obstacles too), the robot, start and goal.

    The keyword arguments mirror the fields of a ``mrrt-scenario/1`` file
    (docs/scenario-format.md); numpy arrays are accepted wherever the file has lists, and in
    the shapes of :func:`mrrt._convert.scenario_fields`: ``obstacles`` an (n, 3) array of
    ``[x, y, r]`` (or a list of such triples), ``static_nodes`` and ``mobile_nodes`` an
    (n, 2) array of positions (or the object, its ``positions`` an array), ``start`` and
    ``goal`` of shape (2,), or (3,) with the heading (yaw, radians) the robot starts with or
    must arrive with. The scenario is validated on construction (start and goal must be
    free) and raises :class:`ScenarioError` naming the bad field.

    A scenario pickles (for :mod:`multiprocessing`) as the dict of its file; the copy builds
    its own world on first use. In Jupyter it shows as a picture (:meth:`_repr_png_`).

    >>> s = Scenario(bounds=[0, 0, 10, 10], start=[1, 1], goal=[9, 9],
    ...              obstacles=[{"type": "circle", "center": [5, 5], "radius": 1.5}])
    >>> s.world_info()["rho"] > 0
    True
    >>> import numpy as np
    >>> Scenario(bounds=[0, 0, 10, 10], start=[1, 1], goal=[9, 9],
    ...          obstacles=np.array([[5, 5, 1.5]])) == s
    True
    """

    __slots__ = ("_data", "_world")

    def __init__(
        self,
        *,
        bounds: Sequence[float] | np.ndarray,
        start: Sequence[float] | np.ndarray,
        goal: Sequence[float] | np.ndarray,
        obstacles: Sequence[Mapping[str, Any]] | Sequence[Sequence[float]] | np.ndarray = (),
        static_nodes: Mapping[str, Any] | np.ndarray | None = None,
        mobile_nodes: Mapping[str, Any] | np.ndarray | None = None,
        robot: Mapping[str, Any] | None = None,
        name: str | None = None,
        failures: Mapping[str, Any] | None = None,
        moving_obstacles: Sequence[Mapping[str, Any]] | np.ndarray = (),
    ) -> None:
        data: dict[str, Any] = {"format": SCENARIO_FORMAT}
        if name is not None:
            data["name"] = name
        data["bounds"] = bounds
        if robot is not None:
            data["robot"] = robot
        data["obstacles"] = obstacles
        if static_nodes is not None:
            data["static_nodes"] = static_nodes
        if mobile_nodes is not None:
            data["mobile_nodes"] = mobile_nodes
        data["start"] = start
        data["goal"] = goal
        if failures is not None:
            data["failures"] = failures
        if len(moving_obstacles) > 0:
            data["moving_obstacles"] = moving_obstacles
        self._data = _validated(data)
        self._world: Any = None

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Scenario:
        """A scenario from the dict of a scenario file (``format`` included)."""
        if not isinstance(data, Mapping):
            kind = type(data).__name__
            raise ScenarioError(
                f"scenario: must be a mapping of fields (a JSON object), got {kind}"
            )
        obj = cls.__new__(cls)
        obj._data = _validated(data)
        obj._world = None
        return obj

    @classmethod
    def load(cls, path: PathLike) -> Scenario:
        """Read a scenario file (JSON, or YAML by its ``.yaml``/``.yml`` suffix)."""
        try:
            data = _io.read_document(path)
        except _io.DocumentError as e:
            raise ScenarioError(str(e)) from None
        if data is None:
            raise ScenarioError(
                f"{_io.shown(path)}: is empty (or only comments): a scenario is a mapping of "
                "fields (docs/scenario-format.md)"
            )
        nav2 = ("resolution", "occupied_thresh", "free_thresh", "negate", "mode")
        if (
            isinstance(data, Mapping)
            and "format" not in data
            and "image" not in data
            and any(k in data for k in nav2)
        ):
            raise ScenarioError(
                f"{_io.shown(path)}: image: missing: this looks like a Nav2 map (it has "
                f"{', '.join(k for k in nav2 if k in data)}) but names no image file"
            )
        if isinstance(data, Mapping) and "image" in data and "format" not in data:
            raise ScenarioError(
                f"{_io.shown(path)}: this is a Nav2 map, not a scenario: use "
                "Scenario.from_map(path, start=..., goal=...) (or `mrrt plan MAP --start X Y "
                "--goal X Y`)"
            )
        data = _with_map_path_from(data, path)
        try:
            return cls.from_dict(data)
        except ScenarioError as e:
            raise ScenarioError(f"{_io.shown(path)}: {_one_line(e)}") from None

    @classmethod
    def from_map(
        cls,
        path: PathLike,
        *,
        start: Sequence[float] | np.ndarray,
        goal: Sequence[float] | np.ndarray,
        robot_radius: float | None = None,
        unknown: str = "blocked",
        robot: Mapping[str, Any] | None = None,
        name: str | None = None,
        **fields: Any,
    ) -> Scenario:
        """A scenario on a map file: a Nav2 map_server YAML (``image``, ``resolution``,
        ``origin``, ...) or a MovingAI ``.map``. The bounds are the map's extent; the map's
        blocked cells (and, by default, its unknown ones: ``unknown="free"`` to plan through
        them) are obstacles, grown by the robot radius. ``robot_radius`` sets the robot's
        radius (default 0.2 m); ``fields`` adds any other scenario field (disks in
        ``obstacles``, sensor nodes, ``moving_obstacles``). Frame: docs/maps.md.

        >>> s = Scenario.from_map("examples/maps/movingai/maze-32-32-2.map",
        ...                       start=[1.5, 1.5], goal=[30.5, 30.5], robot_radius=0.05)
        >>> s.bounds, s.grid["width"], s.grid["blocked"] > 0
        ((0.0, 0.0, 32.0, 32.0), 32, True)
        """
        file = os.path.abspath(os.fspath(path))
        info = map_info(file, unknown)
        data: dict[str, Any] = {"format": SCENARIO_FORMAT}
        data["name"] = name if name is not None else os.path.splitext(os.path.basename(file))[0]
        data["bounds"] = list(info["bounds"])
        data.update(_robot_and_ends(robot, robot_radius, start, goal))
        data["grid"] = (
            {"file": file} if unknown == "blocked" else {"file": file, "unknown": unknown}
        )
        data.update(fields)
        try:
            return cls.from_dict(data)
        except ScenarioError as e:
            raise ScenarioError(f"{_io.shown(path)}: {_one_line(e)}") from None

    @classmethod
    def from_grid(
        cls,
        cells: np.ndarray,
        *,
        resolution: float = 1.0,
        origin: Sequence[float] = (0.0, 0.0),
        start: Sequence[float] | np.ndarray,
        goal: Sequence[float] | np.ndarray,
        robot_radius: float | None = None,
        robot: Mapping[str, Any] | None = None,
        name: str | None = None,
        **fields: Any,
    ) -> Scenario:
        """A scenario on an occupancy grid given as a 2-D boolean array (``True`` blocked),
        row 0 the **top** row as an image is drawn, each cell ``resolution`` metres on a side,
        the lower-left corner at ``origin``. The bounds are the grid's extent.

        >>> import numpy as np
        >>> cells = np.zeros((10, 20), dtype=bool); cells[2:8, 9:11] = True
        >>> s = Scenario.from_grid(cells, resolution=0.5, start=[1, 2.5], goal=[9, 2.5])
        >>> s.bounds
        (0.0, 0.0, 10.0, 5.0)
        """
        a = np.asarray(cells)
        if a.ndim != 2 or a.shape[0] == 0 or a.shape[1] == 0:
            raise ScenarioError(
                f"grid: must be a 2-D array of cells (rows, columns), got shape {a.shape}"
            )
        if a.dtype != bool:
            if not np.issubdtype(a.dtype, np.number) or not np.isin(a, (0, 1)).all():
                raise ScenarioError("grid: cells must be booleans (True blocked) or 0/1")
            a = a.astype(bool)
        ox, oy = (float(v) for v in origin)
        h, w = a.shape
        data: dict[str, Any] = {"format": SCENARIO_FORMAT}
        if name is not None:
            data["name"] = name
        data["bounds"] = [ox, oy, ox + w * float(resolution), oy + h * float(resolution)]
        data.update(_robot_and_ends(robot, robot_radius, start, goal))
        chars = np.where(a, ord("#"), ord(".")).astype(np.uint8)
        data["grid"] = {
            "rows": [row.tobytes().decode("ascii") for row in chars],
            "resolution": float(resolution),
            "origin": [ox, oy],
        }
        data.update(fields)
        return cls.from_dict(data)

    @classmethod
    def from_polygons(
        cls,
        geoms: Any,
        *,
        start: Sequence[float] | np.ndarray,
        goal: Sequence[float] | np.ndarray,
        robot_radius: float | None = None,
        bounds: Sequence[float] | None = None,
        disks: Sequence[Sequence[float]] | np.ndarray = (),
        robot: Mapping[str, Any] | None = None,
        name: str | None = None,
        **fields: Any,
    ) -> Scenario:
        """A scenario among polygon obstacles with holes (each obstacle is its shell minus
        its holes, grown by the robot radius). ``geoms`` is a GeoJSON (``.geojson``,
        ``.json``) or WKT (``.wkt``) file, a shapely ``Polygon`` or ``MultiPolygon`` (or a
        list of them), or a list of polygons given as coordinate rings: each polygon a ring
        ``[[x, y], ...]`` or a list of rings, the shell first, then the holes. ``bounds``
        default to the file's GeoJSON ``bbox``, else to the polygons' bounding box grown by
        5 % of its larger side plus the robot's diameter. ``disks`` adds circular obstacles
        ``[x, y, r]``; ``fields`` any other scenario field.

        >>> s = Scenario.from_polygons([[[2, 0], [3, 0], [3, 8], [2, 8]]],
        ...                            start=[1.5, 4], goal=[3.5, 4], robot_radius=0.2)
        >>> [round(v, 2) for v in s.bounds], len(s.polygons["shapes"])
        ([1.2, -0.8, 3.8, 8.8], 1)
        """
        data: dict[str, Any] = {"format": SCENARIO_FORMAT}
        radius = 0.2 if robot_radius is None else float(robot_radius)
        if robot is not None and robot_radius is None and "radius" in robot:
            radius = float(robot["radius"])
        source = geoms
        if isinstance(geoms, (str, os.PathLike)):
            file = os.path.abspath(os.fspath(geoms))
            try:
                _io.check_input(file)
            except _io.DocumentError as e:
                raise ScenarioError(str(e)) from None
            info = _core.read_polygons(file)
            data["name"] = name if name is not None else os.path.splitext(os.path.basename(file))[0]
            data["polygons"] = {"file": file}
            shapes = info["shapes"]
            file_bounds = info["bounds"]
        else:
            if name is not None:
                data["name"] = name
            shapes = polygon_shapes(geoms)
            data["polygons"] = {"shapes": shapes}
            file_bounds = None
        if bounds is None:
            bounds = file_bounds if file_bounds is not None else _core.padded_bounds(shapes, radius)
        data["bounds"] = [float(v) for v in bounds]
        data.update(_robot_and_ends(robot, robot_radius, start, goal))
        if len(disks):
            data["obstacles"] = np.asarray(disks, dtype=float)
        data.update(fields)
        try:
            return cls.from_dict(data)
        except ScenarioError as e:
            if isinstance(source, (str, os.PathLike)):
                raise ScenarioError(f"{_io.shown(source)}: {_one_line(e)}") from None
            raise

    def save(self, path: PathLike) -> None:
        """Write the scenario to ``path`` (YAML by a ``.yaml``/``.yml`` suffix, else JSON)."""
        try:
            _io.write_text(path, _io.scenario_text(self._data, path))
        except _io.DocumentError as e:
            raise ScenarioError(str(e)) from None

    def to_dict(self) -> dict[str, Any]:
        """The scenario as the dict of its file, defaults filled in."""
        return copy.deepcopy(self._data)

    def get(self, key: str, default: Any = None) -> Any:
        """One field of :meth:`to_dict` (a copy), without copying the rest: a world of
        100,000 obstacles costs a second to copy whole."""
        return copy.deepcopy(self._data.get(key, default))

    def to_json(self) -> str:
        """The scenario as the JSON text of its file."""
        return _io.scenario_text(self._data, "scenario.json")

    def _compiled(self) -> Any:
        """The core's built world for this scenario (built on first use, then reused: a
        scenario never changes after construction)."""
        if self._world is None:
            self._world = _core.World(self._data)
        return self._world

    def __getstate__(self) -> dict[str, Any]:
        return self._data

    def __setstate__(self, data: dict[str, Any]) -> None:
        # The dict was validated and normalised when the pickled scenario was made.
        self._data = data
        self._world = None

    def _repr_png_(self) -> bytes:
        """The scenario drawn by :func:`mrrt.plot.png` (Jupyter shows it)."""
        from . import plot

        return plot.png(self)

    def world_info(self) -> dict[str, Any]:
        """What the planner sees: ``rho`` (Eq. 1), ``robot_radius``, ``min_turn_radius``,
        ``free_bounds`` and the inflated ``disks`` (``center``, ``radius``, ``kind``,
        ``index``)."""
        return self._compiled().info()

    @classmethod
    def paper_default(cls, seed: int = 0, *, map: str = "low_density") -> Scenario:
        """The built-in default world of the paper's section 4, drawn with ``seed``:
        [0, 100]², 120 static nodes (r = 0.1 m), the robot and 4 other mobile nodes
        (R = 0.2 m), low-density circular obstacles, start (5, 5), goal (95, 95).

        ``map`` picks another of the paper's worlds: ``hundred`` (100 obstacles, Figs 17-18)
        or ``series1`` .. ``series5`` (20 to 100 obstacles, Figs 19-20). The worlds are
        drawn by the core (docs/scenario-format.md says how); the same seed gives the same
        world on every machine.
        """
        return cls.from_dict(_core.paper_scenario(seed, map))

    # Read-only views of the fields.
    @property
    def name(self) -> str | None:
        return self._data.get("name")

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        x0, y0, x1, y1 = self._data["bounds"]
        return (x0, y0, x1, y1)

    @property
    def start(self) -> np.ndarray:
        """The start position, shape (2,); its heading is :attr:`start_yaw`."""
        return np.array(self._data["start"][:2], dtype=float)

    @property
    def goal(self) -> np.ndarray:
        """The goal position, shape (2,); its heading is :attr:`goal_yaw`."""
        return np.array(self._data["goal"][:2], dtype=float)

    @property
    def start_yaw(self) -> float | None:
        """The robot's heading at the start, radians (``None``: free), the file's
        ``start: [x, y, yaw]``."""
        end = self._data["start"]
        return float(end[2]) if len(end) > 2 else None

    @property
    def goal_yaw(self) -> float | None:
        """The heading asked for at the goal, radians (``None``: free)."""
        end = self._data["goal"]
        return float(end[2]) if len(end) > 2 else None

    @property
    def robot(self) -> dict[str, Any] | None:
        return copy.deepcopy(self._data.get("robot"))

    @property
    def obstacles(self) -> list[dict[str, Any]]:
        return copy.deepcopy(self._data.get("obstacles", []))

    @property
    def static_nodes(self) -> dict[str, Any] | None:
        return copy.deepcopy(self._data.get("static_nodes"))

    @property
    def mobile_nodes(self) -> dict[str, Any] | None:
        return copy.deepcopy(self._data.get("mobile_nodes"))

    @property
    def failures(self) -> dict[str, Any] | None:
        """The failed static nodes of a sensor-network mission (docs/wsn.md), if any."""
        return copy.deepcopy(self._data.get("failures"))

    @property
    def grid(self) -> dict[str, Any] | None:
        """The occupancy grid, if the scenario has one: ``width``, ``height``, ``resolution``,
        ``origin``, ``bounds`` (its extent) and ``blocked`` (the number of blocked cells);
        :meth:`grid_cells` gives the cells."""
        if "grid" not in self._data:
            return None
        g = self._compiled().grid()
        g.pop("cells", None)
        return g

    def grid_cells(self) -> np.ndarray | None:
        """The grid's cells as a (height, width) boolean array, ``True`` blocked, row 0 the
        top row (as :meth:`from_grid` takes them); ``None`` without a grid."""
        if "grid" not in self._data:
            return None
        g = self._compiled().grid()
        return np.frombuffer(g["cells"], dtype=np.uint8).reshape(g["height"], g["width"]) == 1

    @property
    def polygons(self) -> dict[str, Any] | None:
        """The polygon obstacles, if the scenario has some: ``shapes`` (each polygon a list of
        rings, the shell first, each ring a list of ``(x, y)``) and ``radius`` (how far they
        are grown: the robot radius)."""
        if "polygons" not in self._data:
            return None
        return self._compiled().polygons()

    @property
    def moving_obstacles(self) -> list[dict[str, Any]]:
        """The obstacles that move (docs/closed-loop.md); the planners never see them."""
        return copy.deepcopy(self._data.get("moving_obstacles", []))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and self._data == other._data

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        n_static = len((self._data.get("static_nodes") or {}).get("positions", []))
        n_mobile = len((self._data.get("mobile_nodes") or {}).get("positions", []))
        return (
            f"Scenario(name={self.name!r}, bounds={list(self.bounds)}, "
            f"obstacles={len(self._data.get('obstacles', []))}, static_nodes={n_static}, "
            f"mobile_nodes={n_mobile}, start={self._data['start']}, goal={self._data['goal']})"
        )


def map_info(path: PathLike, unknown: str = "blocked") -> dict[str, Any]:
    """What the core reads from a map file (a Nav2 map_server YAML or a MovingAI ``.map``):
    ``width``, ``height``, ``resolution``, ``origin``, ``bounds`` and ``blocked`` (the number of
    blocked cells). The file, and a Nav2 map's image, must be regular files of at most
    :data:`mrrt.io.MAX_DOCUMENT_BYTES` (a pipe or a device is refused before the core opens
    it); any problem is a :class:`ScenarioError` naming the file and the field."""
    _check_map_file(path)
    return _core.read_map(os.fspath(path), unknown)


def _check_map_file(path: PathLike) -> None:
    """Refuse a map file, or the image a Nav2 map names, that is not a regular file of a
    readable size, before the core opens it."""
    try:
        _io.check_input(path)
    except _io.DocumentError as e:
        raise ScenarioError(str(e)) from None
    if not _io.is_yaml(path):
        return
    try:
        meta = _io.read_document(path)
    except _io.DocumentError:
        return  # the core reads the YAML itself and names what is wrong with it
    image = meta.get("image") if isinstance(meta, Mapping) else None
    if isinstance(image, str) and image:
        target = os.path.join(os.path.dirname(os.fspath(path)), image)
        if not os.path.lexists(target):
            return  # the core checks the YAML's fields first, then says the image is missing
        try:
            _io.check_input(target)
        except _io.DocumentError as e:
            raise ScenarioError(f"{_io.shown(path)}: image: {e}") from None


def _validated(data: Mapping[str, Any]) -> dict[str, Any]:
    """The core's normalised dict of a scenario's fields, after the check the core cannot
    make: a grid's map file that can be read whole (not a pipe or a device)."""
    fields = scenario_fields(data)
    grid = fields.get("grid")
    if isinstance(grid, Mapping):
        file = grid.get("file")
        if isinstance(file, str) and file and grid.get("rows") is None:
            try:
                _check_map_file(file)
            except ScenarioError as e:
                raise ScenarioError(f"grid.file: {_one_line(e)}") from None
    polygons = fields.get("polygons")
    if isinstance(polygons, Mapping) and isinstance(polygons.get("file"), str):
        try:
            _io.check_input(polygons["file"])
        except _io.DocumentError as e:
            raise ScenarioError(f"polygons.file: {_one_line(e)}") from None
    return _core.validate_scenario(fields)


def polygon_shapes(geoms: Any) -> list[list[list[list[float]]]]:
    """Polygons as the core takes them (each a list of rings, the shell first, each ring a
    list of ``[x, y]``) from a shapely ``Polygon`` or ``MultiPolygon``, a list of them, or a
    list of polygons given as rings (a polygon is one ring ``[[x, y], ...]`` or a list of
    rings). Anything else raises :class:`ScenarioError` naming the item."""

    def ring(r: Any, where: str) -> list[list[float]]:
        a = np.asarray(r, dtype=float)
        if a.ndim != 2 or a.shape[1] < 2:
            raise ScenarioError(f"{where}: a ring is a list of [x, y] points, got shape {a.shape}")
        return a[:, :2].tolist()

    def one(g: Any, where: str) -> list[list[list[list[float]]]]:
        kind = getattr(g, "geom_type", None)
        if kind == "Polygon":
            return [
                [ring(g.exterior.coords, f"{where}.exterior")]
                + [ring(h.coords, f"{where}.interiors[{k}]") for k, h in enumerate(g.interiors)]
            ]
        if kind in ("MultiPolygon", "GeometryCollection"):
            return [p for k, part in enumerate(g.geoms) for p in one(part, f"{where}.geoms[{k}]")]
        if kind is not None:
            raise ScenarioError(
                f"{where}: is a {kind}: obstacles are Polygon or MultiPolygon geometries"
            )
        try:
            depth = np.asarray(g, dtype=float).ndim
        except ValueError:
            depth = 3  # rings of different lengths: a shell with holes
        if depth == 2:
            return [[ring(g, where)]]
        if depth == 3:
            return [[ring(r, f"{where}[{k}]") for k, r in enumerate(g)]]
        raise ScenarioError(
            f"{where}: a polygon is a shapely geometry, a ring [[x, y], ...] or a list of rings"
        )

    if getattr(geoms, "geom_type", None) is not None:
        return one(geoms, "polygons")
    out = [p for i, g in enumerate(geoms) for p in one(g, f"polygons[{i}]")]
    if not out:
        raise ScenarioError("polygons: must hold at least one polygon")
    return out


def _one_line(error: Exception) -> str:
    """An error's message on one line (a key or a path holding a newline is escaped)."""
    return _io.shown(str(error))


def _robot_and_ends(
    robot: Mapping[str, Any] | None, radius: float | None, start: Any, goal: Any
) -> dict[str, Any]:
    """The ``robot`` (with ``radius`` set when given), ``start`` and ``goal`` fields of a
    scenario made from a grid."""
    rob = dict(robot or {})
    if radius is not None:
        rob["radius"] = radius
    return {**({"robot": rob} if rob else {}), "start": start, "goal": goal}


def _with_map_path_from(data: Any, path: PathLike) -> Any:
    """A scenario file's ``grid.file`` and ``polygons.file``, when relative, taken from the
    file's own folder."""
    if not isinstance(data, Mapping):
        return data
    for key in ("grid", "polygons"):
        spec = data.get(key)
        if isinstance(spec, Mapping) and isinstance(spec.get("file"), str):
            file = spec["file"]
            if not os.path.isabs(file):
                base = os.path.dirname(os.path.abspath(os.fspath(path)))
                data = dict(data)
                data[key] = {**spec, "file": os.path.normpath(os.path.join(base, file))}
    return data


def as_scenario(scenario: Scenario | Mapping[str, Any] | PathLike) -> Scenario:
    """A :class:`Scenario` (which keeps its built world) from any accepted form."""
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, (str, os.PathLike)):
        return Scenario.load(scenario)
    return Scenario.from_dict(scenario_dict(scenario))


def scenario_dict(scenario: Scenario | Mapping[str, Any] | PathLike) -> dict[str, Any]:
    """The dict of a scenario file from any accepted form; a dict is passed on as it is (the
    core validates it where it is used)."""
    if isinstance(scenario, Scenario):
        return scenario._data
    if isinstance(scenario, Mapping):
        return scenario_fields(scenario)
    if isinstance(scenario, (str, os.PathLike)):
        return Scenario.load(scenario)._data
    kind = type(scenario).__name__
    raise ScenarioError(f"scenario: must be a Scenario, a scenario dict or a file path, got {kind}")
