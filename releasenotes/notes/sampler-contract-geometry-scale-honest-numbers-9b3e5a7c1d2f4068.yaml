---
features:
  - |
    ``plan --dry-run --json`` prints the job plan as JSON (with the measured local time on a
    simulator). A dry run reads and writes nothing on disk.
  - |
    The suite runs on every core in a random order (pytest-xdist, pytest-randomly; the seed is
    printed), each test with a cache folder of its own; Qiskit's and qiskit-aer's own sampler
    tests run against ``CompactSampler`` (``tests/upstream``).
fixes:
  - |
    ``CompactSampler``: every classical register reads the same shots, in shot order (each
    register was rebuilt from its own counts, sorted by outcome: a GHZ state in three 1-bit
    registers gave 1 % joint 000/111 outcomes instead of 86 %); aliased, unmeasured and empty
    registers come back as Qiskit's samplers give them, and a circuit wider than the device or
    not ISA is refused naming it.
  - |
    Geometry has no scale: every tolerance is relative to the domain's size, so a scene and its
    copy scaled by any factor in [1e-12, 1e6] give the same graph and the same lengths scaled
    (at 1e-10 a path went through a wall). A domain side outside [1e-100, 1e100] is refused.
  - |
    Readout-corrected standard errors hold the calibration's noise and the inversion's
    amplification (at 30 % readout error they were a third of the spread).
  - |
    The time against the paper compares the same work: the paper's tables' times for the
    planners and scenarios run (no ratio for a plugin or a grid variant).
  - |
    A plan's time leaves out the process's one-time load of the compiled search, which the
    table reports once; the estimated success of a scaled fake device scales its error rates.
  - |
    Readers take a UTF-8 byte-order mark before a header; a map over 4096 x 4096 cells is
    refused from its header; a ``.scen`` optimum shorter than one move is refused. ``Runner``'s
    ``seed`` and ``frontier_rows`` and a heuristic's complex values are refused naming them.
  - |
    ``--help`` shows each heading and each range once; ``make docs`` prints no INFO log lines.
