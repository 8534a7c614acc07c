"""The installed package imports and reports the crate's version."""
import re

import pvc


def test_package_reports_a_semver_version():
    assert re.fullmatch(r"\d+\.\d+\.\d+", pvc.__version__)
