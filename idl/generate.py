#!/usr/bin/python3
"""Generates the C++ side of the message schema from farm.idl, the single source.

    generate.py IDL --plain HEADER --fast HEADER --cyclone HEADER [--namespace NS]

writes three headers:
  --plain    the plain C++ structs (SI units, std::string, std::array), their constants and
             enums, the Topic enumeration and TopicOf<T>, the list of every message type
             (Messages) and a compile-time field list per struct (Schema<T>::fields: name,
             member pointer, key, string bound), with for_each_field() on top. Includes only the
             standard library, so code that never sees DDS can include it.
  --fast     to_wire()/from_wire() between the plain structs and fastddsgen's classes
             (::farm::X, accessors), and Wire<T> (Type, Support = the PubSubType), in
             namespace NS::fast_wire. Includes "fast/farmPubSubTypes.h".
  --cyclone  the same for idlc's C structs (farm_X, X_desc), in namespace NS::cyclone_wire.
             Includes "cyclone/farm.h".

The IDL subset understood: one `module`, `struct` (with @final; @appendable and @mutable are
refused by the wire rules), `@key` members, the primitive types, bounded `string<N>`, fixed-size
arrays (of primitives, strings or structs declared before; sizes and bounds are numbers),
`const` of a primitive type (an
integer, floating-point, boolean or string literal), `enum`, and `//` and `/* */` comments.
`sequence` is parsed and refused (the Cyclone adapter takes into plain, pointer-free buffers), as
are unbounded strings and @optional (wire rules). Anything else fails with file:line: message.

Comments are the documentation of the plain structs: the comment lines right above a
declaration and the comment after it on its line (with the comment-only lines below it that
start in the same column) are copied to the C++ declaration. A comment may begin with
generator directives, which DDS compilers ignore (they are comments):
  //@enum(Name, PREFIX_)  above consts: these consts (PREFIX_ONE, PREFIX_TWO, ...) are the
                         values of `enum class Name : <const type>` (kOne, kTwo, ...) in C++
  //@type(Name)          after a member: its C++ type is the enum Name (the wire keeps the
                         integer type, which must be the enum's); it starts at Name's first
                         enumerator
  //@default(VALUE)      after a member: its C++ default (otherwise zero, false or empty)
  //@size(CONST)         after an array member: its (outermost) size is the const CONST, which
                         must have that value; C++ names it (std::array<T, kConst>). fastddsgen
                         2.3 emits C++ that does not compile for a bound named in the IDL
                         itself, so the IDL writes the number and names it here
Names: a const ALL_CAPS becomes kAllCaps; a const named by @size is a std::size_t in C++.
"""

import argparse
import os
import re
import sys
import textwrap

PRIMITIVES = {
    # IDL -> (C++, is_integer, bits)
    "boolean": ("bool", False, 8),
    "char": ("char", False, 8),
    "octet": ("std::uint8_t", True, 8),
    "int8": ("std::int8_t", True, 8),
    "uint8": ("std::uint8_t", True, 8),
    "int16": ("std::int16_t", True, 16),
    "uint16": ("std::uint16_t", True, 16),
    "int32": ("std::int32_t", True, 32),
    "uint32": ("std::uint32_t", True, 32),
    "int64": ("std::int64_t", True, 64),
    "uint64": ("std::uint64_t", True, 64),
    "float": ("float", False, 32),
    "double": ("double", False, 64),
}
# Multi-word spellings of the same types.
SPELLINGS = {
    ("short",): "int16",
    ("unsigned", "short"): "uint16",
    ("long",): "int32",
    ("unsigned", "long"): "uint32",
    ("long", "long"): "int64",
    ("unsigned", "long", "long"): "uint64",
}
KEYWORDS = {"module", "struct", "const", "enum", "string", "sequence", "typedef", "union",
            "unsigned", "short", "long", "TRUE", "FALSE", "interface", "bitmask", "bitset",
            "map", "wstring", "wchar", "any", "native", "fixed", "exception"}


class IdlError(Exception):
    def __init__(self, line, message):
        super().__init__(message)
        self.line = line
        self.message = message


# ---- lexer ----------------------------------------------------------------------------------

class Token:
    def __init__(self, kind, value, line, col):
        self.kind, self.value, self.line, self.col = kind, value, line, col

    def __repr__(self):
        return f"{self.kind}:{self.value}@{self.line}"


class Comment:
    def __init__(self, text, line, col, own_line):
        self.text, self.line, self.col, self.own_line = text, line, col, own_line
        self.used = False


TOKEN_RE = re.compile(r"""
    (?P<ws>[ \t\r]+)
  | (?P<nl>\n)
  | (?P<line_comment>//[^\n]*)
  | (?P<block_comment>/\*.*?\*/)
  | (?P<float>[0-9]+\.[0-9]*([eE][+-]?[0-9]+)?|[0-9]+[eE][+-]?[0-9]+)
  | (?P<int>0[xX][0-9a-fA-F]+|[0-9]+)
  | (?P<string>"([^"\\\n]|\\.)*")
  | (?P<ident>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<punct>::|[{}();,<>\[\]=@\-+])
  | (?P<preproc>\#[^\n]*)
""", re.VERBOSE | re.DOTALL)


def lex(text):
    tokens, comments = [], []
    pos, line, line_start = 0, 1, 0
    last_token_line = 0
    while pos < len(text):
        m = TOKEN_RE.match(text, pos)
        if not m:
            raise IdlError(line, f"unexpected character {text[pos]!r}")
        kind = m.lastgroup
        value = m.group(kind)
        col = pos - line_start + 1
        if kind == "nl":
            line += 1
            line_start = m.end()
        elif kind == "line_comment":
            comments.append(Comment(value[2:], line, col, own_line=last_token_line != line))
        elif kind == "block_comment":
            body = value[2:-2]
            for i, part in enumerate(body.split("\n")):
                comments.append(Comment(part.strip().lstrip("*").strip() if i else part.strip(),
                                        line + i, col, own_line=last_token_line != line))
            line += value.count("\n")
            if "\n" in value:
                line_start = pos + value.rfind("\n") + 1
        elif kind == "preproc":
            raise IdlError(line, f"preprocessor directives are not supported: {value.strip()}")
        elif kind != "ws":
            tokens.append(Token(kind, value, line, col))
            last_token_line = line
        pos = m.end()
    tokens.append(Token("eof", "", line, 1))
    return tokens, comments


# ---- model ------------------------------------------------------------------------------------

class Type:
    """kind: primitive | string | struct | enum; dims: array dimensions (outermost first), each
    (value, constant name or None); bound, bound_name: a string's bound."""

    def __init__(self, kind, name, line):
        self.kind, self.name, self.line = kind, name, line
        self.bound, self.bound_name = None, None
        self.dims = []


class Member:
    def __init__(self, name, type_, line):
        self.name, self.type, self.line = name, type_, line
        self.key = False
        self.plain_enum = None  # //@type(Name)
        self.default = None     # //@default(VALUE)
        self.doc = []           # comment lines
        self.trailing = []


class Struct:
    def __init__(self, name, line):
        self.name, self.line = name, line
        self.members, self.doc = [], []
        self.extensibility = None


class Const:
    def __init__(self, name, idl_type, value, line):
        self.name, self.idl_type, self.value, self.line = name, idl_type, value, line
        self.doc, self.trailing = [], []
        self.size = False  # used as an array or string bound


class PlainEnum:
    """An enum class made of consts (//@enum)."""

    def __init__(self, name, prefix, idl_type, line):
        self.name, self.prefix, self.idl_type, self.line = name, prefix, idl_type, line
        self.values = []  # (Const, enumerator name)
        self.doc = []


class IdlEnum:
    def __init__(self, name, line):
        self.name, self.line = name, line
        self.enumerators, self.doc = [], []


class Spec:
    def __init__(self):
        self.module = None
        self.items = []  # Const, PlainEnum, IdlEnum, Struct in declaration order
        self.structs, self.consts, self.plain_enums, self.idl_enums = {}, {}, {}, {}


def camel(name):
    return "".join(part[:1].upper() + part[1:].lower() for part in name.split("_") if part)


def const_name(name):
    return "k" + camel(name)


# ---- parser -----------------------------------------------------------------------------------

DIRECTIVE_RE = re.compile(r"@([a-z_]+)\(([^()]*)\)")


class Parser:
    def __init__(self, text):
        self.tokens, self.comments = lex(text)
        self.i = 0
        self.spec = Spec()
        self.pending_enum = None  # PlainEnum being filled by consecutive consts

    # -- tokens
    def peek(self, k=0):
        return self.tokens[min(self.i + k, len(self.tokens) - 1)]

    def next(self):
        t = self.tokens[self.i]
        self.i += 1
        return t

    def expect(self, value, what=None):
        t = self.next()
        if t.value != value or t.kind in ("string",):
            raise IdlError(t.line, f"expected '{value}'{' ' + what if what else ''}, found "
                                   f"'{t.value or 'end of file'}'")
        return t

    def ident(self, what):
        t = self.next()
        if t.kind != "ident" or t.value in KEYWORDS:
            raise IdlError(t.line, f"expected {what}, found '{t.value or 'end of file'}'")
        return t

    # -- comments
    def leading(self, line):
        """The comment lines directly above `line` (no blank line between), oldest first."""
        out, want = [], line - 1
        for c in reversed(self.comments):
            if c.line > want or c.used:
                if c.line <= want and c.used:
                    break
                continue
            if c.line < want or not c.own_line:
                break
            out.append(c)
            want -= 1
        out.reverse()
        for c in out:
            c.used = True
        return out

    def trailing(self, line):
        """The comment after the declaration ending on `line`, and its continuation lines."""
        out = []
        first = next((c for c in self.comments if c.line == line and not c.own_line
                      and not c.used), None)
        if first is None:
            return out
        out.append(first)
        first.used = True
        want = line + 1
        for c in self.comments:
            if c.line == want and c.own_line and c.col == first.col and not c.used:
                out.append(c)
                c.used = True
                want += 1
        return out

    def directives(self, comments, allowed):
        """Splits the directives off the comments: ({name: (arg, line)}, [text lines])."""
        found, lines = {}, []
        for c in comments:
            text = c.text
            if text.startswith("@"):
                rest = text
                while True:
                    rest = rest.lstrip()
                    m = DIRECTIVE_RE.match(rest)
                    if not m:
                        break
                    name, arg = m.group(1), m.group(2).strip()
                    if name not in allowed:
                        raise IdlError(c.line, f"unknown generator directive //@{name}(...) here "
                                               f"(allowed: {', '.join('@' + a for a in allowed) or 'none'})")
                    found[name] = (arg, c.line)
                    rest = rest[m.end():]
                if rest.startswith("@"):
                    raise IdlError(c.line, f"cannot read the generator directive '{rest.split()[0]}' "
                                           "(expected //@name(argument))")
                text = rest.strip()
                if text:
                    lines.append(text)
            else:
                lines.append(text[1:] if text.startswith(" ") else text)
        return found, lines

    # -- grammar
    def parse(self):
        while self.peek().kind != "eof":
            self.definition(top=True)
        if self.spec.module is None:
            raise IdlError(1, "no module: the structs must be in a module (module farm { ... };)")
        for c in self.comments:
            if c.text.startswith("@") and not c.used:
                raise IdlError(c.line, "a generator directive that belongs to no declaration")
        return self.spec

    def annotations(self):
        out = []
        while self.peek().value == "@":
            at = self.next()
            name = self.ident("an annotation name").value
            args = None
            if self.peek().value == "(":
                self.next()
                parts = []
                while self.peek().value != ")":
                    if self.peek().kind == "eof":
                        raise IdlError(at.line, f"unterminated annotation @{name}(")
                    parts.append(self.next().value)
                self.next()
                args = " ".join(parts)
            out.append((name, args, at.line))
        return out

    def definition(self, top=False):
        start = self.peek()
        annotations = self.annotations()
        t = self.peek()
        if t.value == "module":
            if annotations:
                raise IdlError(t.line, "annotations on a module are not supported")
            self.module(top)
        elif t.value == "struct":
            self.struct(annotations, start.line)
        elif t.value == "const":
            if annotations:
                raise IdlError(t.line, "annotations on a const are not supported")
            self.const(start.line)
            return
        elif t.value == "enum":
            if annotations:
                raise IdlError(t.line, "annotations on an enum are not supported")
            self.idl_enum(start.line)
        elif t.kind == "eof":
            raise IdlError(t.line, "unexpected end of file")
        else:
            raise IdlError(t.line, f"'{t.value}' is not understood here (the generator knows "
                                   "module, struct, const and enum)")
        self.pending_enum = None

    def module(self, top):
        line = self.expect("module").line
        if not top or self.spec.module is not None:
            raise IdlError(line, "one module only: nested or several modules are not supported")
        self.spec.module = self.ident("a module name").value
        self.leading(line)
        self.expect("{")
        while self.peek().value != "}":
            if self.peek().kind == "eof":
                raise IdlError(line, f"module {self.spec.module} is not closed")
            self.definition()
        self.expect("}")
        self.expect(";", "after the module")

    def type_spec(self):
        t = self.next()
        if t.kind != "ident":
            raise IdlError(t.line, f"expected a type, found '{t.value}'")
        words = [t.value]
        if t.value in ("unsigned", "long", "short"):
            while self.peek().value in ("long", "short") and len(words) < 3:
                words.append(self.next().value)
            if words == ["long", "double"] or self.peek().value == "double" and words == ["long"]:
                raise IdlError(t.line, "long double is not supported")
            if tuple(words) not in SPELLINGS:
                raise IdlError(t.line, f"unknown type '{' '.join(words)}'")
            return Type("primitive", SPELLINGS[tuple(words)], t.line)
        name = t.value
        if name in PRIMITIVES:
            return Type("primitive", name, t.line)
        if name == "string":
            ty = Type("string", "string", t.line)
            if self.peek().value != "<":
                raise IdlError(t.line, "unbounded string: the wire rules allow bounded strings "
                                       "only (string<64>)")
            self.next()
            ty.bound, ty.bound_name = self.positive_const("the bound of a string")
            self.expect(">", "after the bound of a string")
            return ty
        if name == "sequence":
            self.expect("<")
            self.type_spec()
            if self.peek().value == ",":
                self.next()
                self.positive_const("the bound of a sequence")
            self.expect(">", "closing the sequence")
            raise IdlError(t.line, "sequence members are not supported by the generator: the "
                                   "Cyclone adapter takes samples into pointer-free buffers; use "
                                   "a fixed-size array and a count")
        if name in ("wstring", "wchar", "any", "fixed", "map"):
            raise IdlError(t.line, f"type '{name}' is not supported")
        if name in self.spec.structs:
            return Type("struct", name, t.line)
        if name in self.spec.idl_enums:
            return Type("enum", name, t.line)
        if self.peek().value == "::":
            raise IdlError(t.line, "scoped names are not supported: name the type declared in "
                                   "this module")
        raise IdlError(t.line, f"unknown type '{name}' (a struct or enum must be declared "
                               "before it is used)")

    def positive_const(self, what):
        t = self.next()
        if t.kind == "int":
            value = int(t.value, 0)
            name = None
        elif t.kind == "ident" and t.value in self.spec.consts:
            raise IdlError(t.line, f"{what} named by the const {t.value}: fastddsgen 2.3 emits C++ "
                                   f"that does not compile for it; write the number (and "
                                   f"//@size({t.value}) after an array member)")
        else:
            raise IdlError(t.line, f"expected {what} (an integer or a const), found '{t.value}'")
        if value <= 0:
            raise IdlError(t.line, f"{what} must be positive")
        return value, name

    def literal(self, idl_type, line):
        neg = False
        if self.peek().value in ("-", "+"):
            neg = self.next().value == "-"
        t = self.next()
        if t.kind == "int":
            v = int(t.value, 0)
            v = -v if neg else v
        elif t.kind == "float":
            v = float(t.value)
            v = -v if neg else v
        elif t.value in ("TRUE", "FALSE"):
            v = t.value == "TRUE"
        elif t.kind == "string":
            v = t.value
        else:
            raise IdlError(t.line, f"expected a literal, found '{t.value}' (constant "
                                   "expressions are not supported)")
        if self.peek().value not in (";",):
            raise IdlError(self.peek().line, "constant expressions are not supported: write the "
                                             "value")
        kind = idl_type.kind
        if kind == "primitive":
            cpp, is_int, bits = PRIMITIVES[idl_type.name]
            if is_int:
                if not isinstance(v, int) or isinstance(v, bool):
                    raise IdlError(line, f"{idl_type.name} constant needs an integer value")
                signed = not cpp.startswith("std::u")
                lo, hi = (-(1 << (bits - 1)), (1 << (bits - 1)) - 1) if signed else (0, (1 << bits) - 1)
                if not lo <= v <= hi:
                    raise IdlError(line, f"{v} does not fit in {idl_type.name}")
            elif idl_type.name == "boolean" and not isinstance(v, bool):
                raise IdlError(line, "boolean constant needs TRUE or FALSE")
            elif idl_type.name in ("float", "double") and (isinstance(v, bool) or isinstance(v, str)):
                raise IdlError(line, f"{idl_type.name} constant needs a number")
            elif idl_type.name == "char":
                raise IdlError(line, "char constants are not supported")
        elif kind == "string":
            if not isinstance(v, str):
                raise IdlError(line, "string constant needs a string literal")
        else:
            raise IdlError(line, "constants of this type are not supported")
        return v

    def const(self, start_line):
        line = self.expect("const").line
        doc_comments = self.leading(start_line)
        directives, doc = self.directives(doc_comments, {"enum"})
        ty = self.type_spec()
        if ty.kind not in ("primitive", "string"):
            raise IdlError(line, "a const must have a primitive or string type")
        name = self.ident("a constant name").value
        self.expect("=")
        value = self.literal(ty, line)
        end = self.expect(";", "after the constant").line
        if name in self.spec.consts or name in self.spec.structs:
            raise IdlError(line, f"'{name}' is declared twice")
        c = Const(name, ty, value, line)
        _, c.trailing = self.directives(self.trailing(end), set())
        c.doc = doc
        self.spec.consts[name] = c
        if "enum" in directives:
            arg, dline = directives["enum"]
            parts = [p.strip() for p in arg.split(",")]
            if len(parts) != 2 or not re.fullmatch(r"[A-Z][A-Za-z0-9]*", parts[0]) or \
                    not re.fullmatch(r"[A-Z][A-Z0-9_]*_", parts[1]):
                raise IdlError(dline, "//@enum needs (CppName, PREFIX_), e.g. //@enum(Role, ROLE_)")
            if ty.kind != "primitive" or not PRIMITIVES[ty.name][1]:
                raise IdlError(line, "//@enum consts must have an integer type")
            if parts[0] in self.spec.plain_enums:
                raise IdlError(dline, f"enum {parts[0]} is declared twice")
            e = PlainEnum(parts[0], parts[1], ty, dline)
            e.doc = doc
            c.doc = []
            self.spec.plain_enums[e.name] = e
            self.spec.items.append(e)
            self.pending_enum = e
        e = self.pending_enum
        if e is not None and name.startswith(e.prefix):
            if ty.name != e.idl_type.name:
                raise IdlError(line, f"{name}: every value of enum {e.name} has type "
                                     f"{e.idl_type.name}")
            enumerator = const_name(name[len(e.prefix):])
            if any(v.value == value for v, _ in e.values):
                raise IdlError(line, f"{name}: the value {value} is already in enum {e.name}")
            e.values.append((c, enumerator))
        else:
            self.pending_enum = None
            self.spec.items.append(c)

    def idl_enum(self, start_line):
        line = self.expect("enum").line
        e = IdlEnum(self.ident("an enum name").value, line)
        _, e.doc = self.directives(self.leading(start_line), set())
        self.expect("{")
        while True:
            e.enumerators.append(self.ident("an enumerator").value)
            if self.peek().value == ",":
                self.next()
                continue
            break
        self.expect("}")
        self.expect(";", "after the enum")
        self.spec.idl_enums[e.name] = e
        self.spec.items.append(e)

    def struct(self, annotations, start_line):
        line = self.expect("struct").line
        name = self.ident("a struct name").value
        if name in self.spec.structs or name in self.spec.consts:
            raise IdlError(line, f"'{name}' is declared twice")
        s = Struct(name, line)
        _, s.doc = self.directives(self.leading(start_line), set())
        for a, args, aline in annotations:
            if a in ("final", "appendable", "mutable"):
                if s.extensibility:
                    raise IdlError(aline, f"struct {name}: two extensibility annotations")
                s.extensibility = a
                if args is not None:
                    raise IdlError(aline, f"@{a} takes no argument")
            else:
                raise IdlError(aline, f"annotation @{a} on a struct is not supported")
        if s.extensibility != "final":
            raise IdlError(line, f"struct {name} must be @final (XCDR1): the only extensibility "
                                 f"Fast DDS 2.9 and Cyclone DDS 0.10 agree on"
                                 f"{', found @' + s.extensibility if s.extensibility else ''}")
        if self.peek().value == ":":
            raise IdlError(line, "struct inheritance is not supported")
        self.expect("{", f"opening struct {name}")
        names = set()
        while self.peek().value != "}":
            if self.peek().kind == "eof":
                raise IdlError(line, f"struct {name} is not closed")
            m = self.member()
            if m.name in names:
                raise IdlError(m.line, f"{name}.{m.name} is declared twice")
            names.add(m.name)
            s.members.append(m)
        self.expect("}")
        self.expect(";", f"after struct {name}")
        if not s.members:
            raise IdlError(line, f"struct {name} has no member")
        self.spec.structs[name] = s
        self.spec.items.append(s)

    def member(self):
        start = self.peek()
        annotations = self.annotations()
        ty = self.type_spec()
        name_tok = self.ident("a member name")
        m = Member(name_tok.value, ty, name_tok.line)
        while self.peek().value == "[":
            self.next()
            ty.dims.append(self.positive_const("an array size"))
            self.expect("]")
        if self.peek().value == ",":
            raise IdlError(name_tok.line, "declare one member per line")
        end = self.expect(";", f"after member {m.name}").line
        for a, args, aline in annotations:
            if a == "key":
                if args is not None and args.upper() not in ("TRUE",):
                    raise IdlError(aline, "@key takes no argument")
                m.key = True
            elif a == "optional":
                raise IdlError(aline, "@optional is not allowed: Cyclone DDS 0.10 sends XCDR2 "
                                      "for it, which Fast DDS 2.9 does not read (wire rules)")
            else:
                raise IdlError(aline, f"annotation @{a} on a member is not supported")
        _, m.doc = self.directives(self.leading(start.line), set())
        directives, m.trailing = self.directives(self.trailing(end), {"type", "default", "size"})
        if "size" in directives:
            arg, dline = directives["size"]
            c = self.spec.consts.get(arg)
            if not ty.dims:
                raise IdlError(dline, f"//@size({arg}) on {m.name}, which is not an array")
            if c is None or isinstance(c.value, bool) or not isinstance(c.value, int):
                raise IdlError(dline, f"//@size({arg}): no integer const {arg} declared before")
            if c.value != ty.dims[0][0]:
                raise IdlError(dline, f"//@size({arg}): {arg} is {c.value}, the array has "
                                      f"{ty.dims[0][0]} entries")
            ty.dims[0] = (c.value, arg)
            c.size = True
        if "type" in directives:
            arg, dline = directives["type"]
            e = self.spec.plain_enums.get(arg)
            if e is None:
                raise IdlError(dline, f"//@type({arg}): no //@enum({arg}, ...) declared before")
            if ty.kind != "primitive" or ty.name != e.idl_type.name or ty.dims:
                raise IdlError(dline, f"//@type({arg}) needs a member of type {e.idl_type.name}")
            m.plain_enum = e
        if "default" in directives:
            arg, dline = directives["default"]
            if ty.dims or ty.kind not in ("primitive",) or m.plain_enum:
                raise IdlError(dline, "//@default is supported on scalar primitive members only")
            if not re.fullmatch(r"-?[0-9]+(\.[0-9]*)?([eE][+-]?[0-9]+)?|true|false", arg):
                raise IdlError(dline, f"//@default({arg}): expected a number, true or false")
            m.default = arg
        if m.key and (ty.dims or ty.kind not in ("primitive",)):
            raise IdlError(m.line, "@key is supported on scalar primitive members only")
        return m


# ---- C++ emission -----------------------------------------------------------------------------

HEADER_NOTE = "// Generated from {idl} by idl/generate.py at build time: do not edit, edit the IDL."


def comment_block(lines, indent):
    return [f"{indent}//{' ' + line if line else ''}" for line in lines]


def declaration(decl, comment, indent, width=100):
    """`decl` with `comment` after it, or above it (wrapped) if the line would be too long."""
    if not comment:
        return [indent + decl]
    line = f"{indent}{decl}  // {comment}"
    if len(line) <= width:
        return [line]
    wrapped = textwrap.wrap(comment, width - len(indent) - 3)
    return comment_block(wrapped, indent) + [indent + decl]


def plain_scalar(spec, m_or_type, plain_enum=None):
    ty = m_or_type
    if plain_enum is not None:
        return plain_enum.name
    if ty.kind == "primitive":
        return PRIMITIVES[ty.name][0]
    if ty.kind == "string":
        return "std::string"
    return ty.name  # struct or enum


def dim_text(dim):
    value, name = dim
    return const_name(name) if name else str(value)


def plain_type(spec, m):
    t = plain_scalar(spec, m.type, m.plain_enum)
    for dim in reversed(m.type.dims):
        t = f"std::array<{t}, {dim_text(dim)}>"
    return t


def plain_default(spec, m):
    ty = m.type
    if ty.dims:
        return "{}"
    if m.plain_enum is not None:
        return f" = {m.plain_enum.name}::{m.plain_enum.values[0][1]}"
    if m.default is not None:
        return f" = {m.default}"
    if ty.kind == "primitive":
        return " = false" if ty.name == "boolean" else " = 0"
    if ty.kind == "enum":
        return f" = {ty.name}::{const_name(spec.idl_enums[ty.name].enumerators[0])}"
    if ty.kind == "struct":
        return "{}"
    return ""


def literal_text(c):
    v = c.value
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, str):
        return v
    cpp = PRIMITIVES[c.idl_type.name][0] if c.idl_type.kind == "primitive" else ""
    if cpp in ("std::uint64_t",):
        return f"{v}ULL"
    if cpp == "std::int64_t":
        return f"{v}LL"
    return str(v)


def emit_plain(spec, idl_name, namespace):
    out = [HEADER_NOTE.format(idl=idl_name), "#pragma once", ""]
    out += [
        "#include <array>", "#include <cstddef>", "#include <cstdint>", "#include <string>",
        "#include <string_view>", "#include <tuple>", "#include <type_traits>", "#include <utility>",
        "", f"namespace {namespace} {{", "",
    ]
    structs = [i for i in spec.items if isinstance(i, Struct)]
    for n, item in enumerate(spec.items):
        if n and (item.doc or not isinstance(item, Const)) and out[-1] != "":
            out.append("")
        if isinstance(item, Const):
            out += comment_block(item.doc, "")
            cpp = "std::size_t" if item.size else (
                "std::string_view" if item.idl_type.kind == "string" else PRIMITIVES[item.idl_type.name][0])
            out += declaration(f"inline constexpr {cpp} {const_name(item.name)} = {literal_text(item)};",
                               " ".join(item.trailing), "")
        elif isinstance(item, PlainEnum):
            out += comment_block(item.doc, "")
            out.append(f"enum class {item.name} : {PRIMITIVES[item.idl_type.name][0]} {{")
            for c, enumerator in item.values:
                out += declaration(f"{enumerator} = {literal_text(c)},", " ".join(c.trailing), "  ")
            out.append("};")
            out.append("")
        elif isinstance(item, IdlEnum):
            out += comment_block(item.doc, "")
            out.append(f"enum class {item.name} : std::uint32_t {{")
            for i, e in enumerate(item.enumerators):
                out.append(f"  {const_name(e)} = {i},")
            out.append("};")
            out.append("")
        elif isinstance(item, Struct):
            out += comment_block(item.doc, "")
            out.append(f"struct {item.name} {{")
            for m in item.members:
                out += comment_block(m.doc, "  ")
                notes = (["key"] if m.key else []) + \
                    ([f"<= {m.type.bound} bytes"] if m.type.kind == "string" else [])
                text = " ".join(m.trailing)
                tail = "; ".join(notes + ([text] if text else []))
                out += declaration(f"{plain_type(spec, m)} {m.name}{plain_default(spec, m)};", tail,
                                   "  ")
            out.append(f"  bool operator==(const {item.name}&) const = default;")
            out.append("};")
            out.append("")

    names = [s.name for s in structs]
    out += [
        "// ---- topics: one per struct, named <module>/<Struct> ----------------------------------",
        "",
        "enum class Topic : std::uint8_t {",
    ]
    out += [f"  k{n}," for n in names]
    out += ["};", f"inline constexpr std::size_t kTopicCount = {len(names)};",
            "inline constexpr std::array<Topic, kTopicCount> kAllTopics = {"]
    out += [f"    Topic::k{n}," for n in names]
    out += ["};", "",
            f'// The DDS topic name, e.g. "{spec.module}/{names[0]}" (its type is "{spec.module}::{names[0]}").',
            "constexpr std::string_view topic_name(Topic topic) {",
            "  switch (topic) {"]
    for n in names:
        out += [f"    case Topic::k{n}:", f'      return "{spec.module}/{n}";']
    out += ["  }", '  return "";', "}", "",
            "template <class T>", "struct TopicOf;"]
    for n in names:
        out += ["template <>", f"struct TopicOf<{n}> {{",
                f"  static constexpr Topic value = Topic::k{n};", "};"]
    out += ["template <class T>", "inline constexpr Topic topic_of = TopicOf<T>::value;", ""]

    out += [
        "// ---- every message type ---------------------------------------------------------------",
        "",
        "template <class... Ts>",
        "struct MessageList {",
        "  static constexpr std::size_t size = sizeof...(Ts);",
        "  // F<Ts...>, e.g. std::variant<Ts...>; Of<W>: std::variant<W<Ts>...>-like, W applied first.",
        "  template <template <class...> class F>",
        "  using Apply = F<Ts...>;",
        "  template <template <class...> class F, template <class> class W>",
        "  using ApplyEach = F<W<Ts>...>;",
        "  // Calls f(std::type_identity<T>{}) for every type, in declaration order.",
        "  template <class F>",
        "  static constexpr void for_each(F&& f) {",
        "    (f(std::type_identity<Ts>{}), ...);",
        "  }",
        "  template <class T>",
        "  static constexpr bool contains = (std::is_same_v<T, Ts> || ...);",
        "};",
        "// Every struct of the IDL, in declaration order (the order of Topic).",
        "using Messages = MessageList<" + ", ".join(names) + ">;",
        "template <class T>",
        "inline constexpr bool is_message = Messages::contains<std::remove_cv_t<T>>;",
        "",
        "// ---- fields -----------------------------------------------------------------------------",
        "",
        "// One member of a message: its IDL name, its member pointer, whether it is a key, and for a",
        "// string (or an array of strings) its bound in bytes (0 otherwise).",
        "template <class S, class M>",
        "struct Field {",
        "  using Struct = S;",
        "  using Type = M;",
        "  std::string_view name;",
        "  M S::*member;",
        "  bool key;",
        "  std::size_t max_bytes;",
        "};",
        "",
        "// Schema<T>::name, ::fields (a std::tuple of Field, in IDL order) for every message type.",
        "template <class T>",
        "struct Schema;",
    ]
    for s in structs:
        out += ["template <>", f"struct Schema<{s.name}> {{",
                f'  static constexpr std::string_view name = "{s.name}";',
                "  static constexpr auto fields = std::make_tuple("]
        entries = []
        for m in s.members:
            bound = m.type.bound if m.type.kind == "string" else 0
            entries.append(f'      Field<{s.name}, {plain_type(spec, m)}>{{"{m.name}", &{s.name}::{m.name}, '
                           f'{"true" if m.key else "false"}, {bound}}}')
        out.append(",\n".join(entries) + ");")
        out.append("};")
    out += [
        "",
        "// The number of fields of a message type.",
        "template <class T>",
        "inline constexpr std::size_t field_count = std::tuple_size_v<decltype(Schema<T>::fields)>;",
        "",
        "// Calls f(field) for every Field of T, in IDL order.",
        "template <class T, class F>",
        "constexpr void for_each_field(F&& f) {",
        "  std::apply([&](const auto&... field) { (f(field), ...); }, Schema<T>::fields);",
        "}",
        "// Calls f(name, value) for every field of `sample`, in IDL order (value: a reference to the",
        "// member, const if `sample` is).",
        "template <class T, class F>",
        "  requires is_message<std::remove_cvref_t<T>>",
        "constexpr void for_each_field(T&& sample, F&& f) {",
        "  for_each_field<std::remove_cvref_t<T>>(",
        "      [&](const auto& field) { f(field.name, sample.*(field.member)); });",
        "}",
        "",
        f"}}  // namespace {namespace}",
        "",
    ]
    return "\n".join(out)


class WireStyle:
    """How one vendor's generated type names its members."""

    def __init__(self, vendor):
        self.vendor = vendor

    def struct_type(self, spec, name):
        return f"::{spec.module}::{name}" if self.vendor == "fast" else f"{spec.module}_{name}"

    def enum_type(self, spec, name):
        return f"::{spec.module}::{name}" if self.vendor == "fast" else f"{spec.module}_{name}"

    def member(self, obj, name):
        return f"{obj}.{name}()" if self.vendor == "fast" else f"{obj}.{name}"


def conversion_lines(spec, style, m, direction):
    """Statements converting member m between `s` (plain) and `w` (wire)."""
    plain = f"s.{m.name}"
    wire = style.member("w", m.name)
    lines = []
    depth = len(m.type.dims)
    indices = [f"i{k}" for k in range(depth)]
    ind = "".join(f"[{i}]" for i in indices)
    p, w = plain + ind, wire + ind
    ty = m.type
    if ty.kind == "struct":
        stmt = f"to_wire({p}, {w});" if direction == "to" else f"from_wire({w}, {p});"
    elif ty.kind == "string":
        if style.vendor == "fast":
            stmt = f"{w} = {p};" if direction == "to" else f"{p} = {w}.to_string();"
        else:
            stmt = f"copy_string({p}, {w});" if direction == "to" else f"{p} = from_c_string({w});"
    elif m.plain_enum is not None:
        wire_cpp = PRIMITIVES[ty.name][0]
        stmt = (f"{w} = static_cast<{wire_cpp}>({p});" if direction == "to"
                else f"{p} = static_cast<{m.plain_enum.name}>({w});")
    elif ty.kind == "enum":
        stmt = (f"{w} = static_cast<{style.enum_type(spec, ty.name)}>({p});" if direction == "to"
                else f"{p} = static_cast<{ty.name}>({w});")
    else:
        stmt = f"{w} = {p};" if direction == "to" else f"{p} = {w};"
    indent = "  "
    for k, dim in enumerate(ty.dims):
        lines.append(f"{indent}for (std::size_t {indices[k]} = 0; {indices[k]} < {dim[0]}; ++{indices[k]}) {{")
        indent += "  "
    lines.append(indent + stmt)
    for k in range(depth):
        indent = indent[:-2]
        lines.append(indent + "}")
    return lines


def emit_wire(spec, idl_name, namespace, vendor):
    style = WireStyle(vendor)
    base = os.path.splitext(os.path.basename(idl_name))[0]
    include = f'"fast/{base}PubSubTypes.h"' if vendor == "fast" else f'"cyclone/{base}.h"'
    title = ("fastddsgen's classes (C++, accessors)" if vendor == "fast"
             else "idlc's C structs (bounded strings as char arrays)")
    out = [HEADER_NOTE.format(idl=idl_name), "#pragma once",
           f"// The plain structs <-> {title}.",
           "// Strings must have been validated (within their bound, no NUL): a longer one would be",
           "// cut.", ""]
    out += ["#include <cstddef>", "#include <cstdint>"]
    if vendor == "cyclone":
        out += ["#include <cstring>"]
    if vendor == "fast":
        out += ["#include <fastcdr/exceptions/Exception.h>", ""]
    out += ["#include <string>", "#include <type_traits>", "", f"#include {include}",
            f'#include "idl/{base}_messages.h"', "",
            f"namespace {namespace}::{vendor}_wire {{", ""]
    if vendor == "cyclone":
        out += [
            "// string<N> is char[N + 1] in C.",
            "template <std::size_t N>",
            "inline void copy_string(const std::string& from, char (&to)[N]) {",
            "  const std::size_t n = from.size() < N - 1 ? from.size() : N - 1;",
            "  std::memcpy(to, from.data(), n);",
            "  to[n] = '\\0';",
            "}",
            "template <std::size_t N>",
            "inline std::string from_c_string(const char (&from)[N]) {",
            "  return std::string(from, strnlen(from, N));",
            "}",
            "",
        ]
    if vendor == "fast":
        out += [
            "// fastddsgen 2.x's deserialize() catches only NotEnoughMemoryException: a payload with an",
            "// unknown encapsulation or a boolean other than 0 or 1 throws BadParamException out of",
            "// DataReader::take_next_sample, on Fast DDS's receive thread, and ends the process. Guarded",
            "// refuses any payload the CDR reader throws on, and leaves the sample default-constructed",
            "// whenever it returns false: the DataReader ignores the result and hands the sample out, and a",
            "// default one (turbine_id 0, empty strings) is what the participants' checks reject, where a",
            "// half-read one could pass them.",
            "template <class PubSubType, class Type>",
            "class Guarded final : public PubSubType {",
            " public:",
            "  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {",
            "    try {",
            "      if (PubSubType::deserialize(payload, data)) return true;",
            "    } catch (const eprosima::fastcdr::exception::Exception&) {",
            "    }",
            "    *static_cast<Type*>(data) = Type();",
            "    return false;",
            "  }",
            "};",
            "",
        ]
    out += ["// Wire<T>::Type: the generated type of the plain struct T" +
            ("; Support: its PubSubType, Guarded." if vendor == "fast" else "; desc(): its topic descriptor."),
            "template <class T>", "struct Wire;"]
    structs = [i for i in spec.items if isinstance(i, Struct)]
    for s in structs:
        out += ["template <>", f"struct Wire<{s.name}> {{",
                f"  using Type = {style.struct_type(spec, s.name)};"]
        if vendor == "fast":
            out.append(f"  using Support = Guarded<::{spec.module}::{s.name}PubSubType, "
                       f"{style.struct_type(spec, s.name)}>;")
        else:
            out.append(f"  static const dds_topic_descriptor_t* desc() {{ return &{spec.module}_{s.name}_desc; }}")
        out.append("};")
    out.append("")
    for s in structs:
        wt = style.struct_type(spec, s.name)
        # Both generators agree with the plain struct on every array's length and string bound.
        for m in s.members:
            if m.type.dims and vendor == "cyclone":
                out.append(f"static_assert(std::extent_v<decltype({wt}::{m.name})> == {m.type.dims[0][0]});")
            if m.type.kind == "string" and vendor == "cyclone" and not m.type.dims:
                out.append(f"static_assert(sizeof({wt}::{m.name}) == {m.type.bound + 1});")
            if m.type.dims and vendor == "fast":
                out.append(f"static_assert(std::tuple_size_v<std::remove_cvref_t<decltype(std::declval<{wt}&>()"
                           f".{m.name}())>> == {m.type.dims[0][0]});")
        out.append(f"inline void to_wire(const {s.name}& s, {wt}& w) {{")
        for m in s.members:
            out += conversion_lines(spec, style, m, "to")
        out += ["}", f"inline void from_wire(const {wt}& w, {s.name}& s) {{"]
        for m in s.members:
            out += conversion_lines(spec, style, m, "from")
        out += ["}", ""]
    out += [f"}}  // namespace {namespace}::{vendor}_wire", ""]
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("idl")
    ap.add_argument("--plain", required=True)
    ap.add_argument("--fast", required=True)
    ap.add_argument("--cyclone", required=True)
    ap.add_argument("--namespace", default="farm::transport")
    args = ap.parse_args()
    try:
        with open(args.idl, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        print(f"{args.idl}: error: {e.strerror}", file=sys.stderr)
        return 1
    try:
        spec = Parser(text).parse()
        if not any(isinstance(i, Struct) for i in spec.items):
            raise IdlError(1, "no struct: nothing to generate")
    except IdlError as e:
        print(f"{args.idl}:{e.line}: error: {e.message}", file=sys.stderr)
        return 1
    name = os.path.basename(args.idl)
    outputs = {
        args.plain: emit_plain(spec, name, args.namespace),
        args.fast: emit_wire(spec, name, args.namespace, "fast"),
        args.cyclone: emit_wire(spec, name, args.namespace, "cyclone"),
    }
    for path, content in outputs.items():
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        old = None
        if os.path.exists(path):
            with open(path, encoding="utf-8") as f:
                old = f.read()
        if old != content:  # unchanged headers keep their time stamp: no needless rebuild
            with open(path, "w", encoding="utf-8") as f:
                f.write(content)
    return 0


if __name__ == "__main__":
    sys.exit(main())
