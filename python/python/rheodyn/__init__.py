"""rheodyn from Python: a rigid machine body on hereditary viscoelastic mounts with vibration
absorbers, in the frequency and the time domain (the library behind the ``rheodyn`` command).

>>> import rheodyn
>>> case = rheodyn.Case.load("cases/paper_machine.toml")
>>> r = case.response(from_hz=46, to_hz=53, points=701)       # dict of numpy arrays
>>> r["paw1.x.level_db"].max()                                # doctest: +SKIP
>>> case.modes()["f_hz"]                                      # doctest: +SKIP
>>> t = case.tune(band=(48, 51.25)); t["optimum_hz"]          # doctest: +SKIP
>>> s = rheodyn.Case.load("cases/paper_machine_startup.toml").simulate(duration=5.0)
>>> s["observe.paw1.acceleration.x"], s.summary["verdict"]    # doctest: +SKIP

Every method is the command of the same name (``rheodyn response``, ``modes``, ``tune``,
``simulate``, ``validate``) with its options as keyword arguments, and returns what the
command writes: columns keyed by their CSV names, ``simulate``'s ``/summary`` attributes.

* ``Case.load(path)``, ``Case.from_toml(text, name="case.toml")``: a validated case.
* ``case.set(key, value)``: a NEW case with the override ``--set key=value`` (the value a
  Python value: float, int, bool, str, list, dict, numpy array), validated again exactly like
  the file; ``case.overrides`` lists them, ``case.text`` is the overridden TOML.
* ``case.response(from_hz=None, to_hz=None, points=None, order=1)`` -> dict of numpy arrays.
* ``case.modes()`` -> dict of numpy arrays (``mode``, ``f_hz``, ``decay_1_per_s``,
  ``damping_ratio``, ``dominant``).
* ``case.tune(band, search=None, order=1, quantity="acceleration", channels=None,
  mistune=None, vary_damping=False)`` -> dict (``optimum_hz``, ``max_level_db``,
  ``worst_channel``, ``tuned_hz``, ``max_level_db_curve``, ``channels``, ``unreachable``,
  ``robust`` with ``mistune``, ``damping`` with ``vary_damping``).
* ``case.simulate(dt=None, duration=None, every=None, speed_hz=None, history=None,
  tolerance=None, progress=None)`` -> :class:`Simulation`. The GIL is released while it
  computes; ``progress(t, duration)`` is called about every 0.1 s of wall time and once at
  the end; Ctrl-C raises ``KeyboardInterrupt`` within about 0.1 s.
* ``case.validate(at=None, tolerance=1e-3, dt=None, max_duration=300.0, progress=None)``
  -> dict (``max_error``, ``settled``, ``agrees``, ``speeds``, ``reports``: per speed its
  ``speed_hz``, ``dt``, ``max_error``, ``worst`` channel and every compared channel);
  ``progress(i, t, t_end)`` for the ``i``-th speed, about every 0.1 s; the library's
  validation has no stop hook, so Ctrl-C raises ``KeyboardInterrupt`` when it returns.

Every option is checked by the command's plan in the library (``rheodyn::plan``), the same
guards as the command line's, before any work. Errors: :class:`CaseError` (a ``ValueError``)
for a case that does not validate, with ``file``, ``line``, ``column`` and ``key``;
``ValueError`` naming the keyword (attribute ``option``; ``None`` when the case lacks what
the command needs, e.g. an absorber to tune) for a bad option; ``RuntimeError`` for a
computation that fails.
"""

from ._rheodyn import Case, CaseError, __version__

__all__ = ["Case", "CaseError", "Simulation", "__version__"]


class Simulation:
    """A time-domain run kept in memory (``Case.simulate``).

    ``sim["observe.paw1.acceleration.x"]`` (or ``sim.channels[...]``): a trace channel as a
    numpy array, keyed by its name in the CSV trace of ``rheodyn simulate -o x.csv`` (``time``
    first, every ``every``-th step); ``sim.time``; ``sim.paths`` and ``sim.units``: each
    channel's HDF5 dataset path (``observe/paw1/acceleration/x``) and units (``m s-2``); ``sim.tracking``: the order-tracking rows
    keyed by their HDF5 paths (``tracking/order1/...``); ``sim.summary``: the SPEC section 7
    summary, the ``/summary`` attributes of the HDF5 trace; ``sim.complete``,
    ``sim.stop_reason``, ``sim.steps``, ``sim.dt_s``, ``sim.every``, ``sim.history``,
    ``sim.warnings`` (the step check's, also issued as ``UserWarning``).
    """

    def __init__(self, fields):
        self.channels = fields["channels"]
        self.paths = fields["paths"]
        self.units = fields["units"]
        self.tracking = fields["tracking"]
        self.summary = fields["summary"]
        self.stop_reason = fields["stop_reason"]
        self.complete = fields["complete"]
        self.steps = fields["steps"]
        self.dt_s = fields["dt_s"]
        self.every = fields["every"]
        self.history = fields["history"]
        self.warnings = fields["warnings"]

    @property
    def time(self):
        """The time of every kept row (s)."""
        return self.channels["time"]

    def __getitem__(self, name):
        return self.channels[name]

    def __contains__(self, name):
        return name in self.channels

    def keys(self):
        """The channel names, in the trace's order."""
        return self.channels.keys()

    def __repr__(self):
        return (
            f"Simulation({len(self.time)} rows x {len(self.channels)} channels, "
            f"{self.steps} steps, {self.stop_reason})"
        )
