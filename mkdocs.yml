# The documentation site: the pages of docs/ and the API reference drawn from the docstrings
# (mkdocstrings). Build it with warnings as errors: `mkdocs build --strict` (into site/).
site_name: sphshock
site_description: SPH parameter studies of shock waves in layered materials
docs_dir: docs
site_dir: site
strict: true
theme:
  name: mkdocs
exclude_docs: |
  prototypes/
hooks:
  - scripts/mkdocs_hooks.py
# a link to a missing page or anchor is a warning, an error with --strict
validation:
  links:
    not_found: warn
    anchors: warn
    unrecognized_links: warn
nav:
  - Home: README.md
  - From Python:
      - API: api.md
  - The method:
      - The scheme: scheme.md
      - Real materials in SPH: energy.md
      - Materials: materials.md
      - Tension: tension.md
      - Peer codes: peers.md
  - Studies:
      - The sweep: sweep.md
      - Treatments: treatments.md
      - Stability: stability.md
      - Accuracy: accuracy.md
      - Plate impact: impact.md
  - Running:
      - Performance: performance.md
      - SLURM: slurm.md
  - Reference:
      - The files: data.md
      - Architecture: architecture.md
      - Testing: testing.md
      - The workflow's config: config.md
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
            separate_signature: true
            show_signature_annotations: true
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - admonition
