"""The ``slingstab-cli`` directive: the command-line reference, read from the typer app itself.

Every command, argument and option is taken from the click command that typer builds
(``typer.main.get_command``), with the help records click prints for ``--help``, so the
reference cannot drift from the program.  (sphinx-click is not used: typer 0.28,
the pinned version, carries its own copy of click, whose classes sphinx-click's ``isinstance``
tests do not recognize, so it would list no option.)
"""
from docutils import nodes
from sphinx.util.docutils import SphinxDirective


def _paragraphs(text):
    return [nodes.paragraph(text=" ".join(block.split())) for block in (text or "").split("\n\n") if block.strip()]


def _section(document, title, ident):
    section = nodes.section(ids=[ident], names=[nodes.fully_normalize_name(ident)])
    section += nodes.title(text=title)
    document.note_implicit_target(section)
    return section


def _parameters(ctx, command):
    """A definition list of the command's arguments and options, as ``--help`` words them."""
    items = nodes.definition_list()
    for param in command.params:
        if getattr(param, "hidden", False):
            continue
        if param.param_type_name == "argument":
            term, text = param.make_metavar(ctx), getattr(param, "help", "") or ""
            text += " (required)" if param.required else " (optional)"
        else:
            term, text = param.get_help_record(ctx)
        item = nodes.definition_list_item()
        item += nodes.term("", "", nodes.literal(text=term))
        definition = nodes.definition()
        definition += _paragraphs(text) or [nodes.paragraph(text="")]
        item += definition
        items += item
    return items


def _command_section(document, ctx, name, command):
    section = _section(document, f"slingstab {name}", f"cli-{name}")
    sub = command.context_class(command, info_name=name, parent=ctx)
    usage = nodes.literal_block(text=" ".join(command.collect_usage_pieces(sub)).join(
        (f"slingstab {name} ", "")))
    section += usage
    section += _paragraphs(command.help)
    section += _parameters(sub, command)
    return section


class CliReference(SphinxDirective):
    """Insert one section per ``slingstab`` command, in the order the program lists them."""

    has_content = False

    def run(self):
        import typer.main

        from slingstab.cli import app

        root = typer.main.get_command(app)
        ctx = root.context_class(root, info_name="slingstab")
        intro = _paragraphs(root.help) + _paragraphs(root.epilog)
        top = nodes.container()
        top += intro
        top += _parameters(ctx, root)
        sections = [_command_section(self.state.document, ctx, name, cmd)
                    for name, cmd in root.commands.items()]
        return [top, *sections]


def setup(app):
    app.add_directive("slingstab-cli", CliReference)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
