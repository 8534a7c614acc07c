//! `pvc-log`: MCAP run logs, written in one place for both the CLI and the Python package.
