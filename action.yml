# evbook's own GitHub Action: on a pull request, build every vehicle of the repository, check its committed
# workbooks and report what changed against the base branch (verdicts first) as the job summary, one sticky
# comment and a JSON artifact. A team's workflow (docs/ci.md):
#
#     steps:
#       - uses: actions/checkout@v4
#       - uses: <owner>/evbook@<tag>
#         with:
#           fail-on: regressions
#
# Every input reaches the scripts through the step's environment, never pasted into a script, so no input
# value is run as shell code. tests/test_ci_wiring.py runs these steps' scripts on a git repository it makes.
name: evbook review
description: >-
  Build every evbook vehicle of the repository, check the committed workbooks, and report the pull request's
  changes against its base branch (verdicts first) as the job summary, one sticky comment and a JSON artifact.
author: evbook
branding:
  icon: battery-charging
  color: green

inputs:
  base:
    description: The git ref to compare with (by default the pull request's base branch, fetched when missing).
    default: origin/${{ github.base_ref }}
  fail-on:
    description: >-
      What fails the job (evbook review-repo --fail-on, comma-separated): regressions, verdicts, inputs,
      outputs, snapshots, any, never. Empty: review-repo's default, a verdict that got worse or a stale
      committed snapshot.
    default: ""
  tolerances:
    description: A tolerance file (review-repo --tolerances); empty reads evbook-tolerances.yaml at the root when there is one.
    default: ""
  tol:
    description: Tolerances, whitespace-separated, each as review-repo --tol takes it (NAME=abs:X,rel:Y, unit:UNIT=abs:X, default=rel:Y).
    default: ""
  paths:
    description: Only the vehicles at or under these paths (whitespace-separated, relative to the repository's top); empty for all.
    default: ""
  python-version:
    description: The Python that runs evbook (actions/setup-python).
    default: "3.11"
  install-from:
    description: >-
      What pip installs as evbook. Empty: this action's own checkout (evbook is not on the package index),
      so the tag the workflow names is the evbook that runs. Or a path, a git URL, a wheel.
    default: ""
  comment:
    description: Post the report as one sticky pull-request comment (true or false).
    default: "true"
  artifact:
    description: Name of the artifact with the JSON and markdown reports and the built workbooks; empty for none.
    default: evbook-report
  github-token:
    description: Token for the sticky comment (needs pull-requests write).
    default: ${{ github.token }}

outputs:
  code:
    description: evbook review-repo's exit code (0 nothing per fail-on, 1 something per fail-on, 2 an error).
    value: ${{ steps.review.outputs.code }}
  report-json:
    description: Path of the JSON report.
    value: evbook-report.json
  report-markdown:
    description: Path of the markdown report.
    value: evbook-report.md

runs:
  using: composite
  steps:
    - uses: actions/setup-python@v5
      with:
        python-version: ${{ inputs.python-version }}

    - name: Install evbook
      id: install
      shell: bash
      env:
        INSTALL_FROM: ${{ inputs.install-from }}
        ACTION_PATH: ${{ github.action_path }}
      run: |
        python -m pip install --disable-pip-version-check -q "${INSTALL_FROM:-$ACTION_PATH}"
        evbook --version

    - name: Fetch the base
      id: base
      shell: bash
      env:
        BASE: ${{ inputs.base }}
      run: |
        # a default (shallow) checkout has no base branch: fetch its tip, which is all review-repo reads
        if ! git rev-parse --verify -q "$BASE^{commit}" >/dev/null && [ "${BASE#origin/}" != "$BASE" ]; then
          git fetch --no-tags --depth=1 origin "+refs/heads/${BASE#origin/}:refs/remotes/$BASE"
        fi

    - name: Build the workbooks
      id: build
      shell: bash
      run: |
        # outside the working tree, which review-repo reads: a built workbook there would be a vehicle added
        out="${RUNNER_TEMP:-$(mktemp -d)}/evbook-out"
        mkdir -p "$out"
        echo "dir=$out" >> "$GITHUB_OUTPUT"
        git ls-files -z '*.yaml' '*.yml' | while IFS= read -r -d '' f; do
          if grep -q '^vehicle:' "$f"; then
            evbook build "$f" -o "$out/$(echo "${f%.*}" | tr '/' '_').xlsx" --force || exit 2
          fi
        done

    - name: Check the committed workbooks
      id: check
      shell: bash
      env:
        EVBOOK_CACHE: "0"        # evbook's optional cache off: every result reported is computed here
      run: |
        set +e
        git ls-files -z '*.xlsx' | xargs -0 -r evbook check
        echo "code=$?" >> "$GITHUB_OUTPUT"

    - name: Review the vehicles against the base
      id: review
      shell: bash
      env:
        BASE: ${{ inputs.base }}
        FAIL_ON: ${{ inputs.fail-on }}
        TOLERANCES: ${{ inputs.tolerances }}
        TOL: ${{ inputs.tol }}
        PATHS: ${{ inputs.paths }}
        EVBOOK_CACHE: "0"
      run: |
        args=(--base "$BASE" --markdown evbook-report.md --json evbook-report.json --format text)
        if [ -n "$FAIL_ON" ]; then args+=(--fail-on "$FAIL_ON"); fi
        if [ -n "$TOLERANCES" ]; then args+=(--tolerances "$TOLERANCES"); fi
        read -r -a tols <<< "$TOL"
        for t in "${tols[@]}"; do args+=(--tol "$t"); done
        read -r -a paths <<< "$PATHS"
        set +e
        evbook review-repo "${args[@]}" -- "${paths[@]}"
        echo "code=$?" >> "$GITHUB_OUTPUT"

    - name: Job summary
      id: summary
      if: always()
      shell: bash
      run: |
        if [ -f evbook-report.md ]; then cat evbook-report.md >> "$GITHUB_STEP_SUMMARY"; fi

    - name: Reports and workbooks as an artifact
      if: always() && inputs.artifact != ''
      uses: actions/upload-artifact@v4
      with:
        name: ${{ inputs.artifact }}
        path: |
          evbook-report.json
          evbook-report.md
          ${{ steps.build.outputs.dir }}
        if-no-files-found: ignore

    - name: Sticky comment
      if: >-
        always() && inputs.comment == 'true' && github.event_name == 'pull_request'
        && github.event.pull_request.head.repo.full_name == github.repository
      uses: actions/github-script@v7
      with:
        github-token: ${{ inputs.github-token }}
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

    - name: Fail per fail-on and the workbook check
      id: verdict
      if: always()
      shell: bash
      env:
        CHECK_CODE: ${{ steps.check.outputs.code }}
        REVIEW_CODE: ${{ steps.review.outputs.code }}
      run: |
        if [ -n "$CHECK_CODE" ] && [ "$CHECK_CODE" != "0" ]; then
          echo "evbook check found stale or broken workbooks"; exit 1
        fi
        exit "${REVIEW_CODE:-2}"
