# pre-commit hooks of evbook (https://pre-commit.com): in a repository of vehicles, add to .pre-commit-config.yaml
#   - repo: <evbook's repository>
#     rev: <a tag>
#     hooks:
#       - id: evbook-snapshot
#       - id: evbook-check
# See docs/ci.md.
- id: evbook-snapshot
  name: evbook snapshot (refresh <vehicle>.values.tsv beside each vehicle file)
  description: Writes the results of each changed vehicle file by defined name; fails when it rewrote one, so that the new results are reviewed and committed.
  entry: evbook snapshot --hook
  language: python
  files: \.ya?ml$
  pass_filenames: true
- id: evbook-check
  name: evbook check (committed workbooks agree with their formulas, the Python model and their build)
  description: Recomputes every formula of each committed workbook with an independent engine; fails on stale results, overwritten formulas or disagreement.
  entry: evbook check
  language: python
  files: \.xlsx$
  pass_filenames: true
