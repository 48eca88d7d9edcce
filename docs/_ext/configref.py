"""The ``slingstab-config`` directive: the configuration reference, read from the config's JSON Schema.

The schema is the one ``slingstab schema config`` prints (:func:`slingstab.schemas.json_schema`);
each object of it becomes a section with a table of its keys: type, default (or "required"),
description and constraints.  A key without a description is an error, so a new
config key cannot reach the reference undocumented.
"""
import json

from docutils import nodes
from sphinx.errors import ExtensionError
from sphinx.util.docutils import SphinxDirective

#: JSON Schema keywords that constrain a value, in the words the table uses.
CONSTRAINTS = {
    "minimum": "≥ {}", "exclusiveMinimum": "> {}", "maximum": "≤ {}", "exclusiveMaximum": "< {}",
    "minLength": "at least {} characters", "maxLength": "at most {} characters",
    "minItems": "at least {} item(s)", "maxItems": "at most {} items", "pattern": "matches {}",
}
COLUMNS = ("key", "type", "default", "description")


def _ref_name(ref):
    return ref.rsplit("/", 1)[-1]


def type_text(schema):
    """A short human reading of a property's schema: ``number | list | Range``."""
    if "$ref" in schema:
        return _ref_name(schema["$ref"])
    if "const" in schema:
        return json.dumps(schema["const"])
    if "enum" in schema:
        return " | ".join(json.dumps(v) for v in schema["enum"])
    for key in ("anyOf", "oneOf"):
        if key in schema:
            parts = [type_text(s) for s in schema[key] if s.get("type") != "null"]
            return " | ".join(parts) + (" | null" if len(parts) < len(schema[key]) else "")
    if schema.get("type") == "array":
        return f"list of {type_text(schema.get('items', {}))}"
    return schema.get("type", "any")


def constraints_text(schema):
    """Every constraint of a property (and of its alternatives), joined by ``;``."""
    found = [text.format(json.dumps(schema[key])) for key, text in CONSTRAINTS.items() if key in schema]
    for key in ("anyOf", "oneOf"):
        for alternative in schema.get(key, ()):
            inner = constraints_text(alternative)
            nested = "anyOf" in alternative or "oneOf" in alternative
            if inner:
                found.append(inner if nested else f"{type_text(alternative)}: {inner}")
    if schema.get("type") == "array" and "items" in schema:
        inner = constraints_text(schema["items"])
        if inner:
            found.append(f"each item {inner}")
    return "; ".join(found)


def rows(obj):
    """(key, type, default or "required", description and constraints) for each key of a schema object."""
    required = set(obj.get("required", ()))
    out = []
    for key, prop in obj.get("properties", {}).items():
        if not prop.get("description"):
            raise ExtensionError(f"config key {obj.get('title')}.{key} has no description in the schema")
        default = json.dumps(prop["default"], ensure_ascii=False) if "default" in prop else \
            ("required" if key in required else "")
        constraints = constraints_text(prop)
        out.append((key, type_text(prop), default,
                    prop["description"] + (f" Constraints: {constraints}." if constraints else "")))
    return out


def _table(data):
    table = nodes.table()
    group = nodes.tgroup(cols=len(COLUMNS))
    table += group
    group += [nodes.colspec(colwidth=w) for w in (16, 22, 12, 50)]
    head, body = nodes.thead(), nodes.tbody()
    group += [head, body]
    for target, cells in ((head, [COLUMNS]), (body, data)):
        for cells_of_row in cells:
            row = nodes.row()
            for i, text in enumerate(cells_of_row):
                entry = nodes.entry()
                entry += nodes.paragraph("", "", nodes.literal(text=text) if i == 0 and target is body else
                                         nodes.Text(text))
                row += entry
            target += row
    return table


class ConfigReference(SphinxDirective):
    """One section per object of the config schema: the top level first, then each definition."""

    has_content = False

    def run(self):
        from slingstab.schemas import json_schema

        schema = json_schema("config")
        objects = [("Config (top level)", "config-top", schema)]
        objects += [(name, f"config-{name.lower()}", sub) for name, sub in sorted(schema["$defs"].items())]
        sections = []
        for title, ident, obj in objects:
            section = nodes.section(ids=[ident], names=[nodes.fully_normalize_name(ident)])
            section += nodes.title(text=title)
            self.state.document.note_implicit_target(section)
            if obj.get("description"):
                section += nodes.paragraph(text=obj["description"])
            section += _table(rows(obj))
            sections.append(section)
        return sections


def setup(app):
    app.add_directive("slingstab-config", ConfigReference)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
