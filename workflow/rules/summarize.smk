# Aggregation: every case's run, benchmark and error table -> results/summary.nc and .csv.


localrules:
    case_table,
    summarize,


rule case_table:
    """The cases of the study, one row each: axes, scene overrides, paths."""
    output:
        CASES_TABLE,
    params:
        cases=STUDY.case_records(),
    log:
        "logs/case_table.log",
    run:
        STUDY.write_case_table(output[0])
        with open(log[0], "w") as handle:
            print(f"{len(STUDY.cases)} cases -> {output[0]}", file=handle)


rule summarize:
    """Gather all runs into one dataset with the grid axes as dimensions."""
    input:
        cases=CASES_TABLE,
        runs=all_runs(),
        benchmarks=all_benchmarks(),
        code=SUMMARY_SOURCES,
    output:
        nc=SUMMARY_NC,
        csv=SUMMARY_CSV,
    params:
        margin_h=config["summary"]["margin_h"],
    log:
        "logs/summarize.log",
    shell:
        "{PYTHON} -m sphshock.summary {input.cases} --out {output.nc} --csv {output.csv} "
        "--margin-h {params.margin_h} > {log} 2>&1"
