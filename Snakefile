# sphshock parameter study: alpha_rho x Ca ratio x density ratio x layout x resolution.
#   snakemake -j2                                   the default sweep (config/config.yaml)
#   snakemake -j1 results/runs/<case path>.nc       one case
#   snakemake --configfile config/full.yaml -j8     the larger study
#   snakemake --report report.html                  the figures as a report
#   config `impact:` adds the plate-impact study (workflow/rules/impact.smk, docs/impact.md)
# The grid expansion lives in sphshock/studies/grid.py, the aggregation in
# sphshock/studies/summary.py; every study is one interface (sphshock/studies/base.py,
# reached by name through sphshock/studies/registry.py); every rule runs one `sphshock` verb.


from snakemake.utils import min_version

# as pyproject.toml's workflow extra; checked with the Snakemake of requirements.txt (9.27)
min_version("9.0")


configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/summarize.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/stability.smk"
include: "workflow/rules/accuracy.smk"
include: "workflow/rules/treatments.smk"
include: "workflow/rules/impact.smk"


report: "workflow/report/workflow.rst"


rule all:
    """The default sweep: the case table, the summary, its figures and the plate-impact study."""
    default_target: True
    input:
        all_targets(),
        IMPACT_TARGETS,
