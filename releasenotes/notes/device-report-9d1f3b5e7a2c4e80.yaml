---
features:
  - |
    ``reproduce`` on a device backend (``fake:NAME``, ``ibm``) adds a table of each quantum
    planner's ISA circuit on that device per scene: two-qubit gates, estimated success, circuits
    run and estimated QPU seconds, beside its length ratio, expansions and device error.
