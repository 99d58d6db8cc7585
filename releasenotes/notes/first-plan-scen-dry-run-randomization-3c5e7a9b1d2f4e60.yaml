---
features:
  - |
    ``pyastar2d`` is the ``bench`` extra: ``make results`` and ``make bench`` install it, so the
    published search study holds the comparison with a C++ grid A*.
fixes:
  - |
    The first plan on Aer on a fresh machine no longer imports qiskit-ibm-runtime. Aer's
    level-1 pass manager is now built from Qiskit's own stages, without the transpiler's plugin
    discovery. It gives the same circuits as ``generate_preset_pass_manager``, and a test holds
    the two equal.
  - |
    ``scen`` spends less on each problem: the octile heuristic and the distance to the goal
    read the graph's coordinates as contiguous columns, with the same values, and a problem's
    graph is not checked again.
  - |
    A twirled dry run times one randomization of a row and counts it once per randomization,
    so its time no longer grows with ``--shots``.
  - |
    An environment's start, goal, origin or bounds with a subnormal coordinate is refused,
    naming it, as its obstacles' coordinates and every declared real already were.
