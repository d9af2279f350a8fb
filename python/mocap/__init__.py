"""mocap: clean and edit motion-capture takes on space-time curves, from Python.

Every trajectory is a motion path Q(u) and a motion graph S(t), so that P(t) = Q(A^-1(S(t)))
(Snibbe, "A Direct Manipulation Interface for 3D Computer Animation"); edits are displacement
functions. The module is a binding over the C++ library and the `mocap` tool's own jobs, so
each call gives bit for bit what the matching command writes:

    read(path) -> Take                     mocap info / every command's reader
    Take.write(path)                       the writers (format from the extension)
    Take.info() -> dict                    mocap info --json
    fit(take) -> FitResult                 mocap fit (FitResult.to_dict(): its JSON)
    clean(take, **options) -> (Take, dict) mocap clean (the report)
    edit(take, edits) -> (Take, dict)      mocap edit (edits: the edit-list schema)
    resample(take, rate_hz) -> Take        mocap resample
    plot(take, out_dir) -> [files]         mocap plot
    render_path(take, markers) -> array    the path view as an RGB image
    batch(folder, out_dir, jobs=N) -> rows mocap batch (the summary's rows)

Units: mm, s, mm/s. Bad input raises ValueError, a file that cannot be read or written
OSError, each with the message the tool prints. Long calls release the GIL, so threads run
them in parallel. See docs/python.md.
"""

import json as _json
import math as _math
import numbers as _numbers
import operator as _operator
import os as _os
import tempfile as _tempfile
import warnings as _warnings
from collections.abc import Mapping as _Mapping

from . import _mocap
from ._mocap import MarkerFit, Motion, Take

__all__ = [
    "Take", "Motion", "MarkerFit", "FitResult", "read", "fit", "clean", "edit", "resample",
    "plot", "render_path", "batch",
]
__version__ = "0.1.0"


def _path(p):
    return _os.fspath(p)


def _real(name, v):
    """A number argument as a float: TypeError for what is not a real number (bool included);
    an int too large for a float becomes an infinity, which the checks then refuse by name."""
    if isinstance(v, bool) or not isinstance(v, _numbers.Real):
        raise TypeError("%s: expected a number, not %s" % (name, type(v).__name__))
    try:
        return float(v)
    except OverflowError:
        return _math.inf if v > 0 else -_math.inf


def _opt_real(name, v):
    return None if v is None else _real(name, v)


def _index(name, v):
    """A whole-number argument as an int (TypeError for a float, a str, a bool)."""
    if isinstance(v, bool):
        raise TypeError("%s: expected an int, not bool" % name)
    try:
        return _operator.index(v)
    except TypeError:
        raise TypeError("%s: expected an int, not %s" % (name, type(v).__name__)) from None


# The range of the C++ ints the arguments are passed as.
_INT32 = (-2**31, 2**31 - 1)
_INT64 = (-2**63, 2**63 - 1)


def _clamped(name, v, bounds):
    """An int argument within the C++ int's range (its own check then holds it to its rule)."""
    i = _index(name, v)
    if not bounds[0] <= i <= bounds[1]:
        raise ValueError("%s: %d is beyond the range of the argument (%d to %d)"
                         % (name, i, bounds[0], bounds[1]))
    return i


def read(path, *, units=None, bvh_unit_mm=None, ignore_residuals=False):
    """Reads a take (.c3d, .trc, .bvh, .csv, by the extension), as every command reads it.

    units: a CSV file's units, "m", "cm" or "mm" (default: what the file says, else mm).
    bvh_unit_mm: one BVH unit in mm (default 10). ignore_residuals: read a C3D's samples
    that a negative residual flags invalid as valid when their coordinates are not
    (0, 0, 0) (--ignore-residuals). The reader's warnings become UserWarnings and stay in
    Take.warnings. Raises OSError (cannot read) or ValueError (bad file).
    """
    if units is not None and not isinstance(units, str):
        raise TypeError("units: expected a str, not %s" % type(units).__name__)
    return _mocap._read(path, units, _opt_real("bvh_unit_mm", bvh_unit_mm),
                        bool(ignore_residuals))


def _take_info(self):
    """What `mocap info --json` prints for this take, as a dict (schema: docs/reports.md)."""
    return _json.loads(self._info_json())


Take.info = _take_info
_write_take = Take.write


def _take_write(self, path):
    """Writes the take in the format of the path's extension (.c3d, .trc, .bvh, .csv),
    atomically, byte for byte as the tool writes the same take. The writer's warnings become
    UserWarnings. Raises OSError (cannot write) or ValueError (a format that cannot hold the
    take, an unknown extension)."""
    _write_take(self, path)


Take.write = _take_write


class FitResult(_Mapping):
    """The markers fitted by mocap.fit, by name, in the take's order (a read-only mapping
    of MarkerFit). to_dict() is the `mocap fit` JSON; to_json() its text, byte for byte
    the file `mocap fit IN -o OUT.json` writes when the take was read from IN."""

    def __init__(self, markers, header):
        self._markers = {m.name: m for m in markers}
        self._header = header
        self._text = None

    def __getitem__(self, name):
        return self._markers[name]

    def __iter__(self):
        return iter(self._markers)

    def __len__(self):
        return len(self._markers)

    def __repr__(self):
        return "<mocap.FitResult: %d markers>" % len(self)

    @property
    def markers(self):
        """The MarkerFit objects, in the take's order."""
        return list(self._markers.values())

    def to_dict(self):
        """The `mocap fit` JSON as a dict (schema: docs/reports.md)."""
        return _json.loads(self.to_json())

    def to_json(self):
        """The `mocap fit` JSON text (made on the first call)."""
        if self._text is None:
            self._text = _mocap._fit_json(self._header, list(self._markers.values()))
        return self._text


def fit(take, markers=None, tolerance_mm=None, *, max_gap_s=None, graph_tolerance_mm=None,
        refine=True, forward_differenced_graph=False, time_parameters=False):
    """Fits every marker (or those named) as `mocap fit` does: a FitResult of MarkerFit.

    tolerance_mm: the largest distance from a sample to P(t) (None or 0: from the noise);
    max_gap_s: gaps up to this long are bridged (default 0.5 s), longer ones split a marker
    into pieces; graph_tolerance_mm (default: one noise sigma); refine=False is --no-refine;
    forward_differenced_graph and time_parameters as the flags of that name. Each MarkerFit
    has .pieces (Motion: .position(t), .velocity(t), .path, .graph), .segments and the
    errors. The GIL is released while it fits.
    """
    args = _mocap._FitArgs()
    if markers is not None:
        args.markers = [markers] if isinstance(markers, str) else list(markers)
    args.tolerance_mm = _opt_real("tolerance_mm", tolerance_mm)
    args.max_gap_s = _opt_real("max_gap_s", max_gap_s)
    args.graph_tolerance_mm = _opt_real("graph_tolerance_mm", graph_tolerance_mm)
    args.refine = bool(refine)
    args.forward_differenced_graph = bool(forward_differenced_graph)
    args.time_parameters = bool(time_parameters)
    fits, header = _mocap._fit(take, args)
    return FitResult(fits, header)


def clean(take, *, output="", **options):
    """Cleans a take as `mocap clean` does: (the cleaned Take, the report as a dict).

    options: the keys of `mocap clean --config` (tolerance_mm, max_gap_s, rate_hz,
    outlier_sigmas, outlier_min_mm, noise_floor_mm, max_spike_rows, remove_outliers,
    rigid_fill, sharp_turn_deg, mostly_missing_fraction); None leaves the default. An unknown
    key or a bad value raises ValueError with the tool's message. output: the name the report
    gives the output (the tool's -o). The report's schema: docs/reports.md; its "seconds" is
    this call's time.
    """
    cleaned, report = _mocap._clean(take, options, output)
    return cleaned, _json.loads(report)


def edit(take, edits, *, tolerance_mm=None, max_gap_s=None, first=None, output_format=None,
         from_fit=False):
    """Fits every marker and applies an edit list as `mocap edit` does (the same function):
    (Take, report dict), the report as `mocap edit --report` writes it.

    edits: a list of dicts in the edit-list schema (docs/edit-list.md), a dict
    {"edits": [...]}, or the path of an edit-list file. first: apply only the first N.
    output_format: the format the take is for, as `mocap edit -o` takes it from the output's
    extension: None (a marker format: .c3d, .trc, .csv) or "bvh". The edited take holds every
    marker's edited motion at the input's frame times (over the new duration). A BVH take
    is edited from its skeleton (bones rigid) for "bvh", and for any format when the list
    has a `rotate` or moves a joint by IK; it can then be written as BVH too. A marker in
    no edit, and every frame outside every edit's range, is the captured sample itself;
    inside a range the capture's detail rides along with the edit. from_fit=True gives the
    edited fit at every frame instead (`mocap edit --from-fit`). Warnings become
    UserWarnings; an edit that cannot be applied raises ValueError naming it.
    """
    if output_format not in (None, "bvh", "trc", "csv", "c3d"):
        raise ValueError(f"output_format: expected None, 'bvh', 'trc', 'csv' or 'c3d', "
                         f"got {output_format!r}")
    if isinstance(edits, (str, bytes, _os.PathLike)):
        source, text, is_path = _path(edits), "", True
    else:
        doc = edits if isinstance(edits, dict) else {"edits": list(edits)}
        source, text, is_path = "edits", _json.dumps(doc), False
    r = _mocap._edit(take, text, source, is_path, _opt_real("tolerance_mm", tolerance_mm),
                     _opt_real("max_gap_s", max_gap_s),
                     None if first is None else _clamped("first", first, _INT64),
                     output_format or "", bool(from_fit))
    for w in r.warnings:
        _warnings.warn(w, UserWarning, stacklevel=2)
    return r.take, _json.loads(r.report)


def resample(take, rate_hz=None, *, markers=None, exact=False):
    """Interpolates every valid run of the markers (or those named) as Q and S, as
    `mocap resample` does, on the grid k / rate_hz within the take's span (default: the
    input's rate). Points that are not markers go along, linear in time. exact=True inverts
    the arc length by Newton at every frame (--exact)."""
    names = [] if markers is None else ([markers] if isinstance(markers, str) else list(markers))
    return _mocap._resample(take, _opt_real("rate_hz", rate_hz), names, bool(exact))


def plot(take, out_dir, *, markers=None, edits=None, first=None, time_s=None, view="front",
         azimuth_deg=30.0, elevation_deg=20.0, distance_mm=None, width_px=960, tick_frames=None,
         ghost_interval_s=0.25, rotations=None):
    """Writes the picture set and HTML page of `mocap plot` into out_dir (made when missing):
    the gap map, every marker's path in four views, and for the chosen markers (default: the
    three with the most work) their path, motion graph and residuals; with edits (as for
    mocap.edit: a list of dicts, {"edits": [...]} or a file; first: only the first N), the
    motions before and after them, the last edit's range marked. Returns the files written,
    the page last. The arguments are the flags of `mocap plot`."""
    a = _mocap._PlotArgs()
    a.markers = [] if markers is None else ([markers] if isinstance(markers, str) else list(markers))
    a.time_s = -1.0 if time_s is None else _real("time_s", time_s)
    a.view = view
    a.azimuth_deg = _real("azimuth_deg", azimuth_deg)
    a.elevation_deg = _real("elevation_deg", elevation_deg)
    a.distance_mm = 0.0 if distance_mm is None else _real("distance_mm", distance_mm)
    a.width_px = _clamped("width_px", width_px, _INT32)
    a.tick_frames = 0 if tick_frames is None else _clamped("tick_frames", tick_frames, _INT32)
    a.ghost_interval_s = _real("ghost_interval_s", ghost_interval_s)
    a.rotations = [] if rotations is None else list(rotations)
    if edits is not None:
        if isinstance(edits, (str, bytes, _os.PathLike)):
            a.edits_source, a.edits_is_path = _path(edits), True
        else:
            doc = edits if isinstance(edits, dict) else {"edits": list(edits)}
            a.edits_source, a.edits_text = "edits", _json.dumps(doc)
        if first is not None:
            a.first = _clamped("first", first, _INT64)
    # out_dir is made when the pictures are written (and only then: a refused call leaves
    # nothing behind).
    return _mocap._plot(take, _path(out_dir), a)


def render_path(take, markers=None, *, view="front", width_px=960, height_px=640,
                azimuth_deg=30.0, elevation_deg=20.0, distance_mm=None, time_s=None,
                edit_range_s=None, tick_interval_s=None, tolerance_mm=None, title=""):
    """The motion path view of the markers (default: every marker), each fitted as
    `mocap fit` fits it: the path Q, the samples as dots, ticks at equal time steps, removed
    spikes as crosses; ghosts fading back from time_s; edit_range_s=(start, end) draws the
    green and red range bars. Returns a (height_px, width_px, 3) uint8 RGB array."""
    a = _mocap._RenderArgs()
    a.markers = [] if markers is None else ([markers] if isinstance(markers, str) else list(markers))
    a.view = view
    a.width_px = _clamped("width_px", width_px, _INT32)
    a.height_px = _clamped("height_px", height_px, _INT32)
    a.azimuth_deg = _real("azimuth_deg", azimuth_deg)
    a.elevation_deg = _real("elevation_deg", elevation_deg)
    a.distance_mm = _opt_real("distance_mm", distance_mm)
    a.time_s = _opt_real("time_s", time_s)
    a.tick_interval_s = _opt_real("tick_interval_s", tick_interval_s)
    if edit_range_s is not None:
        r = tuple(edit_range_s)
        if len(r) != 2:
            raise ValueError("edit_range_s: expected (start, end) in s, not %d numbers" % len(r))
        a.edit_range_s = tuple(_real("edit_range_s", x) for x in r)
    a.tolerance_mm = _opt_real("tolerance_mm", tolerance_mm)
    a.title = title
    return _mocap._render_path(take, a)


def batch(paths, out_dir="cleaned", *, jobs=None, shard=None, config=None, plots=None,
          force=False, progress=False, units=None, bvh_unit_mm=None):
    """Cleans a whole shoot as `mocap batch` does, writing the same files (the cleaned
    takes, their reports, OUTDIR/batch_summary[.shard-I-of-N].csv and .json), and returns the
    summary's rows (dicts: file, output, status, duration_s, markers, gaps_filled, ...).

    paths: a folder of takes, a manifest (JSON or text), or a list of take paths (written to
    a temporary text manifest, which the summary's "input" then names). jobs: worker threads
    (default: the core count); shard: "I/N" or (I, N); config: a --config file; plots: a
    folder for the pictures; progress=True prints a line per take on stderr. A usage error
    raises ValueError, Ctrl-C KeyboardInterrupt once the running takes are done; takes that
    fail are rows with status "failed".
    """
    manifest = None
    if isinstance(paths, (list, tuple)):
        fd, manifest = _tempfile.mkstemp(prefix="mocap-batch-", suffix=".txt")
        with _os.fdopen(fd, "w") as f:
            for p in paths:
                f.write(_os.path.abspath(_path(p)) + "\n")
        paths = manifest
    try:
        a = _mocap._BatchArgs()
        a.input = _path(paths)
        a.output_dir = _path(out_dir)
        if shard is not None:
            a.shard = shard if isinstance(shard, str) else "%d/%d" % tuple(shard)
        a.config = "" if config is None else _path(config)
        a.plots = "" if plots is None else _path(plots)
        a.jobs = 0 if jobs is None else _clamped("jobs", jobs, _INT32)
        if not 0 <= a.jobs <= 1024:
            raise ValueError("jobs: %r is not in [1, 1024]" % (jobs,))
        a.force = bool(force)
        a.quiet = not progress
        if units is not None and not isinstance(units, str):
            raise TypeError("units: expected a str, not %s" % type(units).__name__)
        if units is not None and units.strip().lower() not in ("m", "cm", "mm"):
            raise ValueError("units: '%s' is not a unit: expected m, cm or mm" % units)
        bvh_unit_mm = _opt_real("bvh_unit_mm", bvh_unit_mm)
        if bvh_unit_mm is not None and not 0 < bvh_unit_mm < float("inf"):
            raise ValueError("bvh_unit_mm: '%s' is not a BVH unit: expected a finite number of "
                             "mm above 0" % bvh_unit_mm)
        a.units = "" if units is None else units
        a.bvh_unit_mm = 0.0 if bvh_unit_mm is None else float(bvh_unit_mm)
        code, error, summary = _mocap._batch(a)
    finally:
        if manifest is not None:
            _os.unlink(manifest)
    if code == 130:
        raise KeyboardInterrupt("mocap batch: interrupted; the rerun finishes the rest")
    if error:
        raise (ValueError if code == 2 else OSError)(error)
    return _json.loads(summary)["takes"] if summary else []
