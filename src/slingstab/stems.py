"""What a file stem given on the command line (``--name``, a chart's name) may be.

Kept apart from :mod:`slingstab.config` so that checking ``--name`` does not
import the configuration machinery (pydantic, YAML: about 0.2 s).
"""
from __future__ import annotations

import re

#: A chart name is a file stem.  One pattern for the config schema (JSON Schema, pydantic) and
#: :data:`NAME_RE`; use ``NAME_RE.fullmatch``, so that "c1\n" is refused.
NAME_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.-]*$"
NAME_RE = re.compile(NAME_PATTERN)
#: Longest chart name: ".NAME.<8>.yaml" temporaries must fit the 255-byte NAME_MAX.
MAX_NAME_LENGTH = 200
