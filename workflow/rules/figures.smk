# Summary figures (under results/figures/, in the config's figure_format), each marked for `snakemake --report`.


localrules:
    figure_errors_vs_alpha_rho,
    figure_errors_vs_resolution,
    figure_cost_vs_resolution,
    figure_stability_map,
    figure_momentum_drift,
    figure_paper_profiles,


rule figure_errors_vs_alpha_rho:
    """Plateau errors against alpha_rho, one figure per layout, one panel per material pair."""
    input:
        summary=SUMMARY_NC,
    output:
        report(
            f"{FIGURES}/errors_vs_alpha_rho/layout~{{layout}}{FIGURE_SUFFIX}",
            caption="../report/errors_vs_alpha_rho.rst",
            category="Plateau errors against alpha_rho",
            labels={"layout": "{layout}"},
        ),
    log:
        "logs/figures/errors_vs_alpha_rho/layout~{layout}.log",
    params:
        code=code_digest("figure"),
        n=figure_n_per_length(),
    run:
        sphshock(
            "figure",
            "errors-vs-alpha-rho",
            input.summary,
            "--layout",
            wildcards.layout,
            "--n-per-length",
            params.n,
            "--out",
            output[0],
            log=log[0],
        )


rule figure_errors_vs_resolution:
    """Plateau errors against n_per_length for the cases run at three or more resolutions."""
    input:
        summary=SUMMARY_NC,
    output:
        report(
            f"{FIGURES}/errors_vs_resolution{FIGURE_SUFFIX}",
            caption="../report/errors_vs_resolution.rst",
            category="Resolution and cost",
        ),
    log:
        "logs/figures/errors_vs_resolution.log",
    params:
        code=code_digest("figure"),
    run:
        sphshock("figure", "errors-vs-resolution", input.summary, "--out", output[0], log=log[0])


rule figure_cost_vs_resolution:
    """Solver and job wall time, and particle-steps per second, against n_per_length."""
    input:
        summary=SUMMARY_NC,
    output:
        report(
            f"{FIGURES}/cost_vs_resolution{FIGURE_SUFFIX}",
            caption="../report/cost_vs_resolution.rst",
            category="Resolution and cost",
        ),
    log:
        "logs/figures/cost_vs_resolution.log",
    params:
        code=code_digest("figure"),
    run:
        sphshock("figure", "cost-vs-resolution", input.summary, "--out", output[0], log=log[0])


rule figure_stability_map:
    """Which cases completed and which became unstable (and when), per layout."""
    input:
        summary=SUMMARY_NC,
    output:
        report(
            f"{FIGURES}/stability_map{FIGURE_SUFFIX}",
            caption="../report/stability_map.rst",
            category="Stability and conservation",
        ),
    log:
        "logs/figures/stability_map.log",
    params:
        code=code_digest("figure"),
        n=figure_n_per_length(),
    run:
        sphshock(
            "figure",
            "stability-map",
            input.summary,
            "--n-per-length",
            params.n,
            "--out",
            output[0],
            log=log[0],
        )


rule figure_momentum_drift:
    """The relative momentum change of the chosen runs over time, per layout."""
    input:
        runs=momentum_runs(),
    output:
        report(
            f"{FIGURES}/momentum_drift{FIGURE_SUFFIX}",
            caption="../report/momentum_drift.rst",
            category="Stability and conservation",
        ),
    log:
        "logs/figures/momentum_drift.log",
    params:
        code=code_digest("figure"),
    run:
        sphshock("figure", "momentum-drift", *input.runs, "--out", output[0], log=log[0])


rule figure_paper_profiles:
    """Profiles of the paper's benchmark (Figs. 2-6) of one run."""
    input:
        run=lambda wildcards: paper_case_path(wildcards.alpha_rho),
    output:
        report(
            f"{FIGURES}/profiles/alpha_rho~{{alpha_rho}}{FIGURE_SUFFIX}",
            caption="../report/paper_profiles.rst",
            category="Profiles of the paper's benchmark",
            labels={"alpha_rho": "{alpha_rho}"},
        ),
    log:
        "logs/figures/profiles/alpha_rho~{alpha_rho}.log",
    params:
        code=code_digest("figure"),
        times=[repr(float(t)) for t in (config["paper_profiles"] or {}).get("times", [])],
    run:
        sphshock(
            "figure",
            "paper-profiles",
            input.run,
            "--times",
            *params.times,
            "--out",
            output[0],
            log=log[0],
        )
