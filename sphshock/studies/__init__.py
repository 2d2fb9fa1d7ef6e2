"""Parameter studies: a workflow config expanded into cases, the summary of their runs, and
the accuracy-cost, stability and interface-treatment studies built on it."""
