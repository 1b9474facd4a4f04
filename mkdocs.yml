site_name: MARSIS flexible-spacecraft simulator
site_description: Mars Express with its MARSIS booms as a ROS 2 Jazzy system, its flight software in the loop
repo_url: ""
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  generated/*.md
  generated/*.txt
  javascripts/mathjax/README.md
  javascripts/iframe-worker/README.md
# the site works opened from disk (site/index.html): page links name their files, the search
# index is loaded without a server (the offline plugin), and MathJax is bundled (no CDN)
use_directory_urls: false
theme:
  name: material
  font: false                  # the system's fonts: no request to a font service (offline)
  features: [navigation.sections, navigation.top, search.highlight, content.code.copy]
  palette:
    - scheme: default
markdown_extensions:
  - admonition
  - tables
  - toc: {permalink: true}
  - pymdownx.superfences
  - pymdownx.details
  - pymdownx.arithmatex: {generic: true}
  - pymdownx.snippets: {base_path: [docs], check_paths: true}
extra:
  # the search's worker shim for file://, bundled (the offline plugin would name a CDN's)
  polyfills: [javascripts/iframe-worker/shim.js]
extra_javascript:
  - javascripts/mathjax.js
  - javascripts/mathjax/tex-svg-full.js
plugins:
  - search
  - offline
  - mkdocstrings:
      handlers:
        python:
          paths: [src/marsis_sim, src/marsis_adcs]
          options: {show_source: false, docstring_style: sphinx, show_root_heading: true, heading_level: 3,
                    members_order: source, merge_init_into_class: true}
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tutorials:
      - Test your own controller: tutorials/your-controller.md
      - Analyse and plot a bag: tutorials/analyse-a-bag.md
      - Reproduce the paper: tutorials/reproduce-the-paper.md
      - Campaigns and the worst case: tutorials/campaigns.md
      - See the spacecraft: tutorials/see-the-spacecraft.md
  - How-to guides: how-to.md
  - Reference:
      - Scenario files: reference/scenarios.md
      - Parameters: reference/parameters.md
      - Command line: reference/cli.md
      - Topics and messages: reference/topics.md
      - The controller interface: reference/controller-interface.md
      - "Flight software: modes, FDIR, telecommands": reference/flight-software.md
      - Exit codes: reference/exit-codes.md
      - Bags: reference/bags.md
      - Campaign specs: reference/campaign-specs.md
      - Python API: reference/api.md
  - The model:
      - Frames and conventions: model/frames.md
      - The boom model: model/booms.md
      - The vehicle: model/vehicle.md
      - Parameter sets and the mass budget: model/parameter-sets.md
      - The paper-consistency audit: model/audit.md
      - The booms' share of the pointing error: model/booms-share.md
  - Benchmarks: benchmarks.md
  - Development: development.md
