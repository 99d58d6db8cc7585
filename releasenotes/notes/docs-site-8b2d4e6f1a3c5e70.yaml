---
other:
  - |
    A Sphinx documentation site (``make docs``, qiskit-sphinx-theme): getting started, the
    planners and their numbers, backends and IBM hardware, the reproduction of the paper, the
    four notebooks rendered from their stored outputs, the CLI reference generated from the
    parser, the API reference and these release notes. Notebooks need the ``notebooks`` extra
    (``pip install "qiskit-astar[notebooks]"``).
