site_name: hexamodel
site_description: Kinematics, dynamics, motion cueing and an FMI 2.0 co-simulation unit for Stewart-Gough flight-simulator motion platforms
repo_name: hexamodel
docs_dir: docs
site_dir: site
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - toc.follow

nav:
  - Home: index.md
  - Conventions: conventions.md
  - Trajectories: trajectories.md
  - Workspace and envelope: workspace.md
  - Dynamics: dynamics.md
  - Design: design.md
  - Motion cueing: cueing.md
  - OMCT and perception: omct.md
  - MPC motion cueing: mpc.md
  - Tuning the washout and the MPC: tuning.md
  - The FMU: fmu.md
  - GUI: gui.md
  - Command line: cli.md
  - Performance: performance.md
  - Development: development.md
  - API reference: api.md

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.inlinehilite
  - pymdownx.superfences:
      custom_fences:
        - name: mermaid
          class: mermaid
          format: !!python/name:pymdownx.superfences.fence_code_format

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src, gui]
          options:
            docstring_style: numpy
            docstring_options:
              warn_unknown_params: false
              warn_missing_types: false
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            show_symbol_type_heading: true
            members_order: source
            heading_level: 3
            merge_init_into_class: true
            show_if_no_docstring: false
            filters: ["!^_"]

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
