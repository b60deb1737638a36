# evbook on pull requests: build every vehicle, check the committed workbooks, and report what changed against
# the base branch (verdicts first) as the job summary, one sticky comment and a JSON artifact.
# Copy this file into a repository of vehicles (docs/ci.md); in evbook's own repository it installs evbook from
# the checkout. Tests: tests/test_ci_wiring.py runs the "review" step's script as written here.
name: evbook

on:
  pull_request:

permissions:
  contents: read
  pull-requests: write        # the sticky comment (a fork's pull request gets a read-only token: summary only)

jobs:
  evbook:
    runs-on: ubuntu-latest
    timeout-minutes: 30
    steps:
      - uses: actions/checkout@v4
        with:
          fetch-depth: 0      # the base branch's tree, for evbook review-repo --base

      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"

      - name: Install evbook
        run: |
          if [ -f pyproject.toml ] && grep -q '^name = "evbook"' pyproject.toml; then pip install .; else pip install evbook; fi

      - name: Build the workbooks
        id: build
        run: |
          mkdir -p evbook-out
          git ls-files -z '*.yaml' '*.yml' | while IFS= read -r -d '' f; do
            if grep -q '^vehicle:' "$f"; then
              evbook build "$f" -o "evbook-out/$(echo "${f%.*}" | tr '/' '_').xlsx" --force || exit 2
            fi
          done

      - name: Check the committed workbooks
        id: check
        continue-on-error: true
        run: |
          git ls-files -z '*.xlsx' | xargs -0 -r evbook check

      - name: Review the vehicles against the base branch
        id: review
        env:
          BASE: origin/${{ github.base_ref }}
        run: |
          set +e
          evbook review-repo --base "$BASE" --markdown evbook-report.md --json evbook-report.json --format text
          echo "code=$?" >> "$GITHUB_OUTPUT"

      - name: Job summary
        if: always()
        run: |
          if [ -f evbook-report.md ]; then cat evbook-report.md >> "$GITHUB_STEP_SUMMARY"; fi

      - name: JSON report and workbooks as an artifact
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: evbook-report
          path: |
            evbook-report.json
            evbook-report.md
            evbook-out/
          if-no-files-found: ignore

      - name: Sticky comment
        if: always() && github.event.pull_request.head.repo.full_name == github.repository
        uses: actions/github-script@v7
        with:
          script: |
            const fs = require('fs');
            if (!fs.existsSync('evbook-report.md')) return;
            const marker = '<!-- evbook review-repo -->';
            const body = marker + '\n' + fs.readFileSync('evbook-report.md', 'utf8');
            const {owner, repo} = context.repo;
            const issue_number = context.issue.number;
            const comments = await github.paginate(github.rest.issues.listComments, {owner, repo, issue_number});
            const mine = comments.find(c => c.body && c.body.startsWith(marker));
            if (mine) {
              await github.rest.issues.updateComment({owner, repo, comment_id: mine.id, body});
            } else {
              await github.rest.issues.createComment({owner, repo, issue_number, body});
            }

      - name: Fail per --fail-on and the workbook check
        if: always()
        run: |
          code="${{ steps.review.outputs.code }}"
          if [ "${{ steps.check.outcome }}" = "failure" ]; then echo "evbook check found stale or broken workbooks"; exit 1; fi
          exit "${code:-2}"
