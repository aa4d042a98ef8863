"""Mission planner of the seed paper: mission graph, criterion, speed optimisation, search."""
