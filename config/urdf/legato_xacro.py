#!/usr/bin/env python3
"""legato-xacro: expand a xacro robot description into plain URDF, without ROS.

Usage: legato-xacro IN.xacro [--package NAME=DIR ...] [--arg NAME:=VALUE ...] [-o OUT] [--strict]

Supported subset: xacro:property (value= or a block of XML), xacro:arg with default, $(arg N),
$(find PKG), xacro:include (nested, relative paths), xacro:macro with params `p`, `p:=default`,
`p:=^`, `p:=^|default`, `*block`, `**block`, xacro:insert_block, xacro:if / xacro:unless,
${python expression} (math names in scope, no builtins), $${ and $$( escapes. Comments of the
input are not kept. Exit codes: 0 ok, 1 usage, 2 error.
"""
import argparse
import copy
import math
import os
import re
import sys
import xml.etree.ElementTree as ET

XACRO_NAMESPACES = ("http://ros.org/wiki/xacro", "http://www.ros.org/wiki/xacro")
TOKEN_RE = re.compile(r"\$\$([{(])|\$\{(.*?)\}|\$\((.*?)\)", re.S)  # $${ $$( | ${expr} | $(subst)
MATH_NAMES = {name: getattr(math, name) for name in (
    "pi e inf nan sin cos tan asin acos atan atan2 sinh cosh tanh sqrt exp log log10 pow fabs "
    "floor ceil radians degrees hypot copysign").split()}
MATH_NAMES.update(abs=abs, min=min, max=max, round=round, int=int, float=float, str=str,
                  bool=bool, len=len)


class XacroError(Exception):
    """A fatal problem in the input: printed as an error, exit code 2."""


class Lazy:
    """A property's text, evaluated on first use in the scope that defined it (as xacro does)."""
    def __init__(self, text, scope, file):
        self.text, self.scope, self.file = text, scope, file


class Block:
    """XML for insert_block: `elements` already expanded (a macro's block parameter), or the
    `source` element of a block property, whose children are expanded where it is inserted."""
    def __init__(self, elements=(), source=None, file=None):
        self.elements, self.source, self.file = elements, source, file


class Scope:
    """Properties and macros of one level (the files, or one macro expansion). eval() reads
    names from it: this level, then the enclosing levels, then the math names."""
    def __init__(self, expander, parent=None):
        self.expander, self.parent, self.values, self.macros = expander, parent, {}, {}

    def owner(self, name, table="values"):
        """The innermost level that defines `name` (None if none does)."""
        level = self
        while level is not None and name not in getattr(level, table):
            level = level.parent
        return level

    def __getitem__(self, name):
        level = self.owner(name)
        if level is None:
            if name in MATH_NAMES:
                return MATH_NAMES[name]
            raise KeyError(name)  # eval() then raises NameError
        value = level.values[name]
        if isinstance(value, Lazy):  # a property defined in terms of itself: RecursionError
            text = self.expander.eval_text(value.text, value.scope, value.file)
            value = level.values[name] = literal(text)
        return value


def literal(value):
    """Property and parameter text that spells a number or boolean becomes one (like xacro)."""
    if not isinstance(value, str):
        return value
    if len(value) >= 2 and value[0] == value[-1] == "'":
        return value[1:-1]
    if "_" not in value:  # Python would read 1_000 as a number; xacro keeps such text
        for convert in (int, float):
            try:
                return convert(value)
            except ValueError:
                pass
    return {"true": True, "True": True, "false": False, "False": False}.get(value, value)


def fmt(value):
    """Text for a value: floats with repr (no precision lost), integers stay integers."""
    return repr(value) if isinstance(value, float) else str(value)


def xacro_name(tag):
    """'{xacro namespace}macro' -> 'macro'; None for a tag or attribute outside xacro."""
    uri, _, name = tag[1:].partition("}") if tag.startswith("{") else ("", "", "")
    return name if uri in XACRO_NAMESPACES else None


def required(node, attr, file):
    if attr not in node.attrib:
        raise XacroError(f"<xacro:{xacro_name(node.tag)}> without {attr}= ({file})")
    return node.get(attr)


def parse_xml(path):
    """Parse one file; its non-xacro namespace prefixes are kept for the output."""
    try:
        root = None
        for event, item in ET.iterparse(path, events=("start-ns", "end")):
            if event == "end":
                root = item
            elif item[0] and item[1] not in XACRO_NAMESPACES and not re.match(r"ns\d+$", item[0]):
                ET.register_namespace(*item)
        return root
    except ET.ParseError as error:
        raise XacroError(f"{path}: line {error.position[0]}: unparsable XML ({error})")
    except OSError as error:
        raise XacroError(f"cannot read {path}: {error.strerror}")


def parse_params(text):
    """'a b:=1 c:=^|2 *origin **body' -> [(kind, name, default or None)], kind '', '*' or '**'."""
    params = []
    for word in text.split():
        kind = "**" if word.startswith("**") else "*" if word.startswith("*") else ""
        name, sep, default = word[len(kind):].partition(":=")
        params.append((kind, name, default if sep else None))
    return params


class Expander:
    def __init__(self, main_file, packages, args, strict):
        self.main_file, self.packages, self.args, self.strict = main_file, packages, args, strict
        self.warned = set()

    def warn(self, message):
        """A warning and the element is skipped; an error with --strict."""
        if self.strict:
            raise XacroError(message)
        if message not in self.warned:  # a macro expanded four times warns once
            self.warned.add(message)
            print(f"legato-xacro: warning: {message}; skipped", file=sys.stderr)

    def substitute(self, text, file):
        """The value of $(arg NAME) or $(find PKG)."""
        words = text.split()
        kind, name = words if len(words) == 2 else (text, "")
        # No --package for a $(find): the folder two levels above IN, if that is the package.
        guess = os.path.dirname(os.path.dirname(os.path.abspath(self.main_file)))
        found = {"arg": self.args, "find": {**{os.path.basename(guess): guess}, **self.packages}}
        if kind in found and name in found[kind]:
            return found[kind][name]
        if kind in found:
            hint = f"--arg {name}:=VALUE" if kind == "arg" else f"--package {name}=DIR"
            raise XacroError(f"$({kind} {name}): not defined ({file}); pass {hint}")
        raise XacroError(f"unsupported substitution $({text}) ({file})")

    def eval_expr(self, expr, scope, file):
        try:
            return eval(expr, {"__builtins__": {}}, scope)
        except XacroError:
            raise
        except RecursionError:
            raise XacroError(f"'${{{expr}}}' ({file}): recursion too deep (a property, macro or "
                             f"include defined in terms of itself?)")
        except NameError as error:
            name = getattr(error, "name", None) or str(error)
            raise XacroError(f"undefined property '{name}' in '${{{expr}}}' ({file})")
        except Exception as error:
            raise XacroError(f"cannot evaluate '${{{expr}}}' ({file}): {error}")

    def eval_text(self, text, scope, file):
        """Text with ${...} and $(...) replaced; a lone ${...} gives the value itself."""
        pieces, pos = [], 0
        for match in TOKEN_RE.finditer(text):
            escaped, expr, subst = match.groups()
            pieces.append(text[pos:match.start()])
            if escaped:
                pieces.append("$" + escaped)
            elif expr is not None:
                pieces.append(self.eval_expr(expr, scope, file))
            else:
                pieces.append(self.substitute(subst, file))
            pos = match.end()
        pieces = [p for p in pieces + [text[pos:]] if not (isinstance(p, str) and not p)]
        return pieces[0] if len(pieces) == 1 else "".join(fmt(p) for p in pieces)

    def add_text(self, dst, text, scope, file):
        """Append expanded text (whitespace-only text is dropped: the output is re-indented)."""
        if text and text.strip():
            text = fmt(self.eval_text(text, scope, file))
            if len(dst):
                dst[-1].tail = (dst[-1].tail or "") + text
            else:
                dst.text = (dst.text or "") + text

    def expand_children(self, src, dst, scope, file):
        """Expand the text and child elements of source element `src` into output element `dst`."""
        self.add_text(dst, src.text, scope, file)
        for child in src:
            self.expand_node(child, dst, scope, file)
            self.add_text(dst, child.tail, scope, file)

    def expand_node(self, node, dst, scope, file):
        name = xacro_name(node.tag)
        if name is None:  # a URDF element: copy it with its attributes evaluated
            attrs = {key: fmt(self.eval_text(value, scope, file))
                     for key, value in node.attrib.items() if xacro_name(key) is None}
            self.expand_children(node, ET.SubElement(dst, node.tag, attrs), scope, file)
        elif name == "property":  # local to the current scope (a macro expansion or the files)
            if "scope" in node.attrib:
                raise XacroError(f"xacro:property scope= is not supported ({file})")
            value = node.get("value")
            scope.values[required(node, "name", file)] = (
                Block(source=node, file=file) if value is None else Lazy(value, scope, file))
        elif name == "arg":  # --arg on the command line wins over the default
            if "default" in node.attrib:
                self.args.setdefault(required(node, "name", file),
                                     fmt(self.eval_text(node.get("default"), scope, file)))
        elif name == "include":
            self.include(node, dst, scope, file)
        elif name == "macro":
            scope.macros[required(node, "name", file)] = (
                parse_params(node.get("params", "")), node, file)
        elif name in ("if", "unless"):
            value = self.eval_text(node.get("value", ""), scope, file)
            word = value.strip().lower() if isinstance(value, str) else bool(value)
            if word not in ("true", "1", "false", "0", True, False):
                raise XacroError(f"xacro:{name} value '{value}' is not a boolean ({file})")
            if (word in ("true", "1", True)) == (name == "if"):
                self.expand_children(node, dst, scope, file)
        elif name == "insert_block":
            block_name = required(node, "name", file)
            level = scope.owner(block_name)
            block = level.values[block_name] if level else None
            if not isinstance(block, Block):
                raise XacroError(f"xacro:insert_block: '{block_name}' is not a block ({file})")
            if block.source is not None:
                self.expand_children(block.source, dst, scope, block.file)
            dst.extend(copy.deepcopy(element) for element in block.elements)
        elif scope.owner(name, "macros") is not None:
            self.call_macro(name, node, dst, scope, file)
        elif name in ("element", "attribute", "call"):
            raise XacroError(f"xacro:{name} is not supported by legato-xacro ({file})")
        else:
            self.warn(f"call to undefined macro '{name}' in {file}")

    def include(self, node, dst, scope, file):
        """Expand another file's content in place, in the current scope."""
        if "ns" in node.attrib:
            raise XacroError(f"xacro:include ns= is not supported ({file})")
        filename = fmt(self.eval_text(required(node, "filename", file), scope, file))
        path = os.path.abspath(os.path.join(os.path.dirname(file), filename))
        if os.path.isfile(path):
            self.expand_children(parse_xml(path), dst, scope, path)
        else:
            self.warn(f"include file '{filename}' not found (included from {file})")

    def call_macro(self, macro, node, dst, scope, file):
        """Bind attributes and blocks (evaluated in the caller's scope), then expand the body."""
        params, body, macro_file = scope.owner(macro, "macros").macros[macro]
        local = Scope(self, scope)  # the caller's names stay visible, as in xacro
        attrs, blocks = dict(node.attrib), list(node)
        for kind, name, default in params:
            if kind:  # *name: the next element of the call; **name: that element's children
                if not blocks:
                    raise XacroError(f"macro '{macro}' needs a block for {kind}{name} ({file})")
                holder = ET.Element("block")
                expand = self.expand_node if kind == "*" else self.expand_children
                expand(blocks.pop(0), holder, scope, file)
                local.values[name] = Block(elements=list(holder))
            elif name in attrs:
                local.values[name] = literal(self.eval_text(attrs.pop(name), scope, file))
            elif default is None:
                raise XacroError(f"macro '{macro}': parameter '{name}' missing ({file})")
            elif default.startswith("^") and scope.owner(name) is not None:
                local.values[name] = scope[name]  # ^ and ^|x: the caller's value
            elif default.startswith("^|"):
                local.values[name] = Lazy(default[2:], local, macro_file)
            elif default.startswith("^"):
                raise XacroError(f"macro '{macro}': '{name}:=^' but the caller has no '{name}' "
                                 f"({file})")
            else:  # a default, evaluated in the macro's scope: it may use earlier parameters
                local.values[name] = Lazy(default, local, macro_file)
        if attrs:
            raise XacroError(f"macro '{macro}' has no parameter {', '.join(attrs)} ({file})")
        self.expand_children(body, dst, local, macro_file)

    def run(self):
        src = parse_xml(self.main_file)
        out, scope = ET.Element(src.tag), Scope(self)
        self.expand_children(src, out, scope, self.main_file)
        for key, value in src.attrib.items():  # root attributes may use the files' properties
            if xacro_name(key) is None:
                out.set(key, fmt(self.eval_text(value, scope, self.main_file)))
        return out


class UsageParser(argparse.ArgumentParser):
    def error(self, message):  # usage errors exit with 1, not argparse's 2
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        sys.exit(1)


def main(argv=None):
    parser = UsageParser(prog="legato-xacro", description="Expand a xacro file into plain URDF.")
    parser.add_argument("input", metavar="IN.xacro")
    parser.add_argument("--package", action="append", default=[], metavar="NAME=DIR",
                        help="where $(find NAME) points")
    parser.add_argument("--arg", action="append", default=[], metavar="NAME:=VALUE",
                        help="set a xacro:arg")
    parser.add_argument("-o", "--output", metavar="OUT.urdf", help="output file (default stdout)")
    parser.add_argument("--strict", action="store_true",
                        help="missing includes and undefined macros are errors")
    opts = parser.parse_args(argv)

    packages, args = {}, {}
    for items, sep, form, table in ((opts.package, "=", "NAME=DIR", packages),
                                    (opts.arg, ":=", "NAME:=VALUE", args)):
        for item in items:
            name, found, value = item.partition(sep)
            if not (name and found and (value or table is args)):
                parser.error(f"expected {form}, got '{item}'")
            table[name] = os.path.abspath(value) if table is packages else value
    try:
        root = Expander(opts.input, packages, args, opts.strict).run()
        ET.indent(root, space="  ")
        source = os.path.basename(opts.input).replace("--", "-")
        text = ('<?xml version="1.0"?>\n'
                f"<!-- Generated by legato-xacro from {source}; edit the xacro, not this. -->\n"
                + ET.tostring(root, encoding="unicode") + "\n")
        if opts.output:
            with open(opts.output, "w", encoding="utf-8") as out:
                out.write(text)
        else:
            sys.stdout.write(text)
    except XacroError as error:
        print(f"legato-xacro: error: {error}", file=sys.stderr)
        return 2
    except RecursionError:
        print("legato-xacro: error: recursion too deep (a property, macro or include defined in "
              "terms of itself?)", file=sys.stderr)
        return 2
    except OSError as error:
        print(f"legato-xacro: error: cannot write {opts.output}: {error.strerror}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
