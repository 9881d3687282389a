# The documentation site: `mkdocs build --strict` (pip install '.[docs]'); tests/docs builds it.
site_name: fuzzysmc
site_description: Sliding mode control with fuzzy-logic tuning for AUV depth control
docs_dir: docs
site_dir: build/site
strict: true
use_directory_urls: false
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
hooks:
  - scripts/mkdocs_hooks.py
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            merge_init_into_class: true
            filters: ["!^_"]
markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.details
validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    unrecognized_links: warn
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - The paper reproduced: paper.md
  - Concepts:
      - The controllers: concepts/controllers.md
      - Fuzzy systems: fuzzy.md
      - Conventions and assumptions: assumptions.md
      - The Theorem 1 gain check: concepts/theorem1.md
      - Architecture and the closed-loop contract: architecture.md
  - How-to guides:
      - Write a scenario: howto/scenario.md
      - Your own vehicle from a log: howto/vehicle.md
      - Vehicles and identification: vehicles.md
      - Design a controller for a vehicle: howto/design.md
      - Tune a controller: howto/tune.md
      - Run a Monte Carlo study: howto/montecarlo.md
      - Monte Carlo studies: montecarlo.md
      - The scenario suite: suite.md
      - Fuzzy systems in other formats: formats.md
      - Tune every controller fairly: tuning.md
      - The tuned leaderboard: tuned_leaderboard.md
      - Export the controller to C: howto/export.md
      - Fly the MAVLink simulator: howto/mavlink-sim.md
      - Fly it over MAVLink (ArduSub): mavlink.md
      - The ArduSub SITL lane:
          - What the committed run shows: sitl/README.md
          - Lane, home 584 m: sitl/lane.md
          - Lane, home 0: sitl/home0/lane.md
          - SITL's thrusters measured: sitl/probe.md
      - Benchmarks: benchmarks.md
  - Reference:
      - Command line (generated): reference/cli.md
      - The command line, in prose: cli.md
      - Scenario keys (generated): reference/scenario.md
      - Python API: reference/api.md
      - Scenario API: reference/api-scenario.md
      - Controllers, plants and estimators API: reference/api-model.md
      - Fuzzy inference API: reference/api-fuzzy.md
      - Figures API: reference/api-plots.md
      - Studies, vehicles and design API: reference/api-studies.md
      - Deployment API: reference/api-deploy.md
  - The C runtime: c_runtime.md
  - Development (tests, CI, the lock): development.md
