"""The keys `plan --json` and `PlanResult.to_dict()` promise, shared by the tests."""

PLAN_JSON_KEYS = (
    "planner",
    "graph",
    "path",
    "length",
    "optimal_length",
    "exact_length",
    "expansions",
    "heuristic_evaluations",
    "heuristic_batches",
    "density",
    "seconds",
)
