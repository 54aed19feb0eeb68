# A scheduled CI job (GitHub Actions syntax) for the nightly report build on a Debian 12 runner. The stage cache and
# the history are kept between runs with actions/cache (a new key each night, restored from the newest), so a night
# recomputes only the stages whose inputs changed. Copy to .github/workflows/ to use it.
name: nightly report
on:
  schedule:
    - cron: "30 2 * * *"
  workflow_dispatch: {}
jobs:
  report:
    runs-on: ubuntu-latest
    container: debian:12
    env:
      XDG_CACHE_HOME: ${{ github.workspace }}/.state   # the cache and history.sqlite go to .state/cmgatlas
      CMGATLAS_COMMIT: ${{ github.sha }}
    steps:
      - run: apt-get update -q && apt-get install -y -q git ca-certificates
      - uses: actions/checkout@v4
      - uses: actions/cache@v4
        with:
          path: .state
          key: cmgatlas-state-${{ github.run_id }}
          restore-keys: cmgatlas-state-
      - run: bash scripts/setup.sh
      # Exit status: 0 ok, 1 a regression against the last run, 2 bad input, 3 a stage failed.
      - run: ./build/cmgatlas report --preset paper --quiet --baseline last --out out/report
      - if: always()
        run: ./build/cmgatlas cache --prune --older-than-days 30 --max-size-mb 8192
      - if: always()
        uses: actions/upload-artifact@v4
        with:
          name: report
          path: out/report
