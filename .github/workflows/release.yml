# A tagged release: the whole test suite, then the bundle target/dist/quadftc-<version>.zip
# (cargo xtask dist: both FMI versions' FMUs for every platform, the SSP and OSP files, the
# licences, a README and SHA-256 checksums), attached to the GitHub release of the tag. Every
# step is an xtask command, which installs what it needs itself (apt-get through sudo, rustup
# targets, zig from PyPI, the Python venv), as on a fresh Debian or Ubuntu machine.
name: release

on:
  push:
    tags: ["v*"]

permissions:
  contents: write

jobs:
  dist:
    runs-on: ubuntu-24.04
    timeout-minutes: 120
    steps:
      - uses: actions/checkout@v4
      - name: test
        run: cargo xtask test
      - name: bundle
        run: cargo xtask dist
      - name: release
        uses: softprops/action-gh-release@v2
        with:
          files: |
            target/dist/quadftc-*.zip
            target/dist/quadftc-*.zip.sha256
