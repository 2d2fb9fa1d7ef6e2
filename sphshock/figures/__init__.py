"""Every matplotlib figure: profiles of a run, the summary figures of a sweep, and the
figures of the accuracy, stability and treatment studies."""
