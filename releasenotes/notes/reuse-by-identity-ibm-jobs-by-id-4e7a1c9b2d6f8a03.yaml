---
features:
  - |
    A hardware run is a record kept as it happens: with ``--run-dir``, each job submitted to IBM
    Quantum is written down (its job id, device, shots, the digests of the ISA circuits sent)
    the moment the service accepts it, and ``run.json`` pins the device and its calibration.
    ``--resume`` asks the service for every recorded job by id: finished ones give their
    results, queued or running ones are waited for, failed or cancelled ones are named by id
    and submitted again only with ``--resubmit-failed``. A resume never asks for another least
    busy device, and after a recalibration it reuses the recorded circuits and results, saying
    so in one warning. Ctrl-C leaves a job running for ``--resume`` where there is a run
    folder, cancels it where there is none, and names it either way.
  - |
    ``plan --json`` reports ``retrieved_jobs`` (an earlier run's jobs fetched by id) and
    ``qpu_pending_jobs`` (jobs whose usage the service still reported as pending); the command
    line prints pending usage as pending, never as 0.
upgrade:
  - |
    Every cache and checkpoint is keyed on the content of what its result depends on
    (``qiskit_astar.backends.identity``): entries written by earlier versions are not read
    again (they are recomputed once). ``structure_key`` and ``template_structure`` are gone;
    ``JobCheckpoints.key`` too (a checkpoint's key is ``identity.JOB``).
  - |
    ``resilience_level`` is refused for a planner whose heuristic asks for no expectation
    values (``cqrw``), where it changed nothing but was recorded as mitigation applied.
fixes:
  - |
    Two circuits that print alike no longer share a transpiled circuit: two
    ``PauliEvolutionGate``\ s of one time and different operators, two sub-circuit gates both
    named ``mixer``, the same gates measured into other classical registers (a fake device's
    compacted circuit), a circuit edited in place. A job checkpoint is read back only by a
    runner of the same description, for the same seeds.
  - |
    The job plan counts the shots a twirled sampler really takes (128 for 100 asked) and the
    QPU time of the readout calibration's shots; an IBM Estimator job counts its shots.
