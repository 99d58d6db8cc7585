---
features:
  - |
    Plan figures draw the exact continuous optimum as a dashed black line with its length,
    keep coinciding paths distinguishable (each later path narrower, in its own dash pattern,
    with its length in the legend) and put the legend beside the map, where it hides no
    obstacle. The summary figure of ``reproduce`` marks the paper's lengths (over our mean
    graph optimum) and times beside ours. New :meth:`qiskit_astar.graph.Graph.shortest_path`.
