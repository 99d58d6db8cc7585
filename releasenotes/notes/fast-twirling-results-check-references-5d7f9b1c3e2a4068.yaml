---
features:
  - |
    Twirling and dynamical decoupling on a fake device run the runtime's own ``Sampler`` on the
    circuit compacted onto its qubits, with the device's noise restricted to them: the same
    bitstrings as on the whole device with the same seed, about 50 times faster (a 5-qubit GHZ
    on FakeFez, 4,000 shots: 0.24 s against 13.5 s), and ``--noise-scale`` now goes with them.
    ``CompactSampler`` takes ``twirling`` and ``dd``.
  - |
    ``make results-check`` (run by CI) reruns a cheap sample of every published study at the
    checkout and fails naming each published result the code no longer gives.
  - |
    The CLI and parameter references are committed in ``docs/reference/`` (``make references``),
    held fresh by a test. A study (``reproduce``, ``scen``) reports its own progress, a bar on a
    terminal or else a line now and then with the time left.
fixes:
  - |
    A dry run's local-time estimate measures rows of random angles at the plan's shots without
    mitigation (ZNE's circuits were counted twice) and takes one job where a row is slow: a
    twirled dry run on FakeFez took minutes.
  - |
    No plan warns of its own long run within a study or beside a progress bar (whose line the
    warning spliced). An obstacle with a subnormal coordinate is refused, naming it.
