---
features:
  - |
    ``qiskit_astar.backends.CompactSampler`` is the fast noisy simulation of a fake device as a
    Qiskit ``BaseSamplerV2``: PUBs of ISA circuits in, bitstrings out (every classical register,
    any parameter shape), each circuit compacted onto the qubits it uses and simulated by Aer
    with the device's noise restricted to them, with the distribution of qiskit-ibm-runtime's
    local testing mode. Any Qiskit code can run on it; ``fake:NAME`` is this sampler plus the
    common parts of every runner.
  - |
    ``mitigation`` (readout, zne, both) applies to every sampling backend: ``aer-shots``, fake
    devices, IBM hardware, any ``BackendV2`` and a caller's ``BaseSamplerV2``.
upgrade:
  - |
    A runner is now one class, :class:`~qiskit_astar.backends.Runner`, composed of parts: what
    executes, how templates become ISA circuits, the mitigation around whatever executes, and
    the accounting. ``FakeDeviceBackend``, ``IBMBackend``, ``DeviceBackend``, ``AerBackend``,
    ``AerShotsBackend``, ``SamplerBackend`` and ``EstimatorBackend`` are gone: use
    :func:`~qiskit_astar.backends.get_backend` with a name or a Qiskit object, or compose a
    ``Runner`` from ``backends.compile`` and an executor.
  - |
    Each job is seeded with its own seed, spawned from the runner's ``seed`` and the job's place
    in the run (a resumed run draws the same ones), and each sample of one estimate (every ZNE
    noise scale, every readout calibration) with a seed of its own. Seeded results differ from
    the previous release's, with the same statistics.
  - |
    ``noise_scale`` beside ``twirling`` or ``dd``, and ``resilience_level`` beside
    ``mitigation``, are refused by their declarations, naming both.
fixes:
  - |
    On the IBM path, ``mitigation`` was dropped for expectation values and recorded as absent:
    a ZNE run was one unmitigated Estimator job whose job checkpoints mixed with unmitigated
    runs. Expectation values now come from the sampler through the same mitigation as on a
    fake device, every row at every noise scale, and the description records it.
  - |
    ZNE's noise scales were sampled with one simulator seed, so their shot noise was correlated
    (0.80-0.85) and Richardson extrapolation cancelled it: the previous release's ZNE gains on
    fake devices were partly that coincidence. The scales are now sampled independently.
  - |
    A caller's object runs with the caller's options: ``AerSimulator(seed_simulator=1)`` and
    ``seed_simulator=2`` no longer give the same plan recorded as seed 0; the options a caller
    changed on a ``BackendV2`` are recorded (``device_options``).
  - |
    Options are recorded from an allow-list of known option names: an option of any other name
    (``access_key``, ``pwd``, ``X-Api-Key``) is never recorded, and if it is set, or the object
    holds state that cannot be written down (a sampler seeded with a NumPy generator), nothing
    it computed is ever resumed from a job checkpoint.
  - |
    What a primitive returns is checked: an empty result, values of the wrong shape or not
    finite, and a device the circuit cannot be mapped to raise ``BackendError`` naming the
    primitive or device (they were ``IndexError``, a bare reshape error, NaN probabilities
    blamed on the planner and an unwrapped ``TranspilerError``);
    ``StatevectorEstimator(default_precision=1e-200)`` gives exact values (it raised
    ``ZeroDivisionError``). Settings given for an object they do not apply to are refused at
    any value (``seed=0`` beside a sampler, ``noise_scale=0`` beside an ``AerSimulator``).
