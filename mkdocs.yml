# The documentation site: `mkdocs serve` (or `mkdocs build`) from the repository root.
# docs/hooks.py writes the command reference and keeps the API pages from taking the `tgc`
# console script for the package.
site_name: tgc, the Taskography compiler
site_description: YAML planning domains and 3D scene graphs compiled to PDDL, unified-planning problems and SAT
docs_dir: docs
theme: readthedocs
strict: true
hooks: [docs/hooks.py]
exclude_docs: hooks.py
nav:
  - Home: index.md
  - A five-minute tour: tour.md
  - The domain language: language.md
  - Scenes and binding: scenes.md
  - Task samplers and suites: samplers.md
  - SCRUB: scrub.md
  - Planners: planners.md
  - SAT: sat.md
  - Resident sessions and tgc serve: sessions.md
  - Benchmarking: benchmarking.md
  - Learned planners: learned.md
  - Your own domain, end to end: own-domain.md
  - Commands and output: cli.md
  - Errors and hostile input: input.md
  - Python API: api.md
  - Design of the compiler: design.md
  - Measured results: results.md
validation:
  nav: {omitted_files: warn, not_found: warn, absolute_links: warn}
  links: {not_found: warn, anchors: warn, absolute_links: warn, unrecognized_links: warn}
markdown_extensions:
  - toc: {permalink: true}
  - tables
  - fenced_code
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          options:
            show_source: false
            show_root_heading: true
            show_root_toc_entry: false
            heading_level: 2
            members_order: source
            show_signature_annotations: true
            separate_signature: true
