site_name: skillplan
site_description: >-
  Task-level programming of mobile manipulators: skills as PDDL, planning, and execution on
  MuJoCo-simulated robots
docs_dir: docs
site_dir: site
strict: true

nav:
  - Home: index.md
  - Command line and Python API: usage.md
  - Goals: goals.md
  - Goal grammar: goals-grammar.md
  - Scenarios: scenarios.md
  - Runs: runs.md
  - Web console: console.md
  - Fleet planning: fleet.md
  - Orders: orders.md
  - Robots: robots.md
  - Benchmarks: benchmarks.md
  - Architecture: architecture.md

theme:
  name: material
  font: false  # the system fonts: the site fetches nothing from elsewhere
  features:
    - navigation.sections
    - navigation.top
    - toc.follow
    - toc.integrate  # the page's headings in the left column: more width for the tables
    - content.code.copy
  palette:
    - scheme: default
      primary: blue grey
      accent: indigo

extra_css:
  - stylesheets/extra.css

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.inlinehilite

validation:  # with strict: true, each of these fails the build
  nav:
    omitted_files: warn  # a page missing from nav
    not_found: warn
    absolute_links: warn
  links:
    not_found: warn  # a broken link between pages
    anchors: warn  # a link to a heading that does not exist
    absolute_links: warn
    unrecognized_links: warn
