"""Helpers the test files share (they never import one another): runs and their measures
(`runs`), the workflow on a copy of it (`workflow`), synthetic runs from the exact solution
(`synthetic`)."""
