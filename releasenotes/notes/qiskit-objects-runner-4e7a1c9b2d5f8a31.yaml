---
features:
  - |
    ``plan(backend=...)``, ``get_backend(...)`` and ``ReproductionSettings(backend=...)`` take
    Qiskit objects besides names: any ``qiskit.providers.BackendV2`` (ISA circuits for its
    ``Target``, run through qiskit-ibm-runtime's ``Sampler`` for IBM backends and fakes and
    through ``BackendSamplerV2`` for any other provider), a ``BaseSamplerV2`` and a
    ``BaseEstimatorV2`` you configured (CQRW-A*'s probabilities through Z-string observables,
    for templates of at most 8 qubits). The object is never closed and its options never
    changed; settings it keeps itself are refused when passed beside it.
  - |
    What ran is recorded by content in ``backend_settings`` and in reproduction cells: class,
    provider package and version, options (never credentials), the Target's fingerprint and
    the mitigation the options switch on. The transpile cache is keyed on the Target's content,
    the QAOA parameter cache on the whole config, the optimiser's settings and the runner's
    description, so two objects that share a name never share a cache entry or a resumed cell.
  - |
    The ISA report and the job plan say in words what a Target does not tell
    (``JobPlan.unknown``): without error rates the estimated success is ``None``, without
    durations the QPU time is ``None``.
  - |
    ``qiskit-astar backends`` lists the objects the Python API takes beyond names.
fixes:
  - |
    A runner reused across ``plan()`` calls reports each plan's own jobs, circuits and shots,
    not its running totals.
deprecations:
  - |
    ``qiskit_astar.backends.Backend`` is now ``qiskit_astar.Runner`` (the old name collided with
    ``qiskit.providers.Backend`` while being something else). ``Backend`` still works in this
    release, with a ``DeprecationWarning``, and goes in the next.
upgrade:
  - |
    ``JobPlan.shot_seconds``, ``estimated_qpu_seconds``, ``max_qpu_seconds`` and
    ``estimated_success`` may be ``None`` (a Target without durations or error rates); a new
    field ``unknown`` says why. The ``fake:NAME`` backend's description records the seed and the
    Target's fingerprint, and the ``ibm`` backend's the device it ran on (never "least busy").
