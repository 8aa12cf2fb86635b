site_name: rbla-sweep
site_description: Design-space sweeps of spring regenerative brake and launch assist (RBLA) mechanisms
docs_dir: docs
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            heading_level: 3
            show_signature_annotations: false
validation:
  links:
    not_found: warn
    anchors: warn
exclude_docs: |
  *.py
nav:
  - Home: index.md
  - Running:
      - Sweeps: sweeps.md
      - Optimize: optimize.md
      - Fleets: fleet.md
      - Dask: dask.md
      - Pictures and the report: plots.md
      - Failure behaviour: failures.md
      - Command line: cli.md
      - Python: python.md
      - Python API: api.md
      - Output columns: COLUMNS.md
  - The model:
      - The model as implemented: model.md
      - Spring types: springs.md
      - The physical model: physical-model.md
      - Drive cycles: cycles.md
  - Vehicles:
      - Heavy vehicles: heavy-vehicles.md
      - The load path: load-path.md
      - Measured cars: measured-cars.md
      - Calibrating to a vehicle: calibration.md
      - From FASTSim: fastsim.md
  - Validation and performance:
      - Reproducing the thesis: thesis.md
      - Benchmarks: benchmarks.md
      - Layout: layout.md
