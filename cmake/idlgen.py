#!/usr/bin/env python3
"""Generates the backend-independent C++ message types and the per-backend glue
from the project's IDL.

The services see plain C++ structs (the rmw pattern of ROS 2, DESIGN.md §4
option 1). fastddsgen and idlc still generate the wire types; this script only
writes the plain structs and the field-by-field converters between them, so the
two backends cannot drift: every converter is derived from the same parse.

The IDL subset is the one the wire contract uses: modules, integer constants,
@final structs, primitive members, fixed arrays, bounded strings and nested
structs. Anything else is an error naming the file and line, so a new construct
cannot be silently mistranslated.

Outputs (under --out):
  types/<path>.hpp          plain structs and constants, one header per IDL file
  types/omni/msg/all.hpp    every generated header
  types/omni/msg/type_support.hpp  declarations tying each type to its glue
  types/omni/msg/test_pattern.hpp  non-trivial fill values for interop tests
  types/omni/msg/fields.hpp        visit_fields(): every leaf field by name, for recorders
  glue/type_support.cpp     the definitions of those declarations
  glue/fastdds_convert.cpp  plain <-> fastddsgen classes
  glue/cyclone_convert.cpp  plain <-> idlc C structs
  schema/schema_hash.cpp    the IDL text hash compiled into every binary
"""

import argparse
import hashlib
import os
import re
import sys

PRIMITIVES = {
    "boolean": "bool",
    "octet": "uint8_t",
    "char": "char",
    "int8": "int8_t",
    "uint8": "uint8_t",
    "int16": "int16_t",
    "uint16": "uint16_t",
    "int32": "int32_t",
    "uint32": "uint32_t",
    "int64": "int64_t",
    "uint64": "uint64_t",
    "float": "float",
    "double": "double",
}

TOKEN_RE = re.compile(
    r'\s*(?:(?P<include>\#include\s*"[^"]+")|(?P<ident>[A-Za-z_][A-Za-z0-9_]*)'
    r"|(?P<number>-?(?:0x[0-9A-Fa-f]+|[0-9]+))|(?P<sym>::|[{}\[\]<>;=,@()]))"
)


class IdlError(Exception):
    pass


class Member:
    def __init__(self, name, kind, type_name, dims, bound):
        self.name = name
        self.kind = kind  # "prim", "string", "struct"
        self.type_name = type_name  # IDL primitive or fully qualified struct name
        self.dims = dims  # list of ints
        self.bound = bound  # string bound


class Struct:
    def __init__(self, scope, name, source):
        self.scope = scope
        self.name = name
        self.source = source
        self.members = []

    @property
    def qname(self):
        return "::".join(self.scope + [self.name])


class Const:
    def __init__(self, scope, name, idl_type, value):
        self.scope = scope
        self.name = name
        self.idl_type = idl_type
        self.value = value


class IdlFile:
    def __init__(self, rel_path):
        self.rel_path = rel_path
        self.includes = []
        self.items = []  # Struct or Const, in order


def strip_comments(text):
    def keep_newlines(m):
        return "\n" * m.group(0).count("\n")

    text = re.sub(r"/\*.*?\*/", keep_newlines, text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def tokenize(text, path):
    tokens = []
    pos = 0
    line = 1
    while pos < len(text):
        m = TOKEN_RE.match(text, pos)
        if not m or m.end() == pos:
            rest = text[pos:].strip()
            if not rest:
                break
            raise IdlError(f"{path}:{line}: unexpected text '{rest[:20]}'")
        line += text.count("\n", pos, m.start(m.lastgroup))
        kind = m.lastgroup
        tokens.append((kind, m.group(kind), line))
        line += text.count("\n", m.start(m.lastgroup), m.end())
        pos = m.end()
    return tokens


class Parser:
    def __init__(self, model, rel_path, tokens):
        self.model = model
        self.path = rel_path
        self.tokens = tokens
        self.i = 0
        self.file = IdlFile(rel_path)

    def error(self, msg):
        line = self.tokens[min(self.i, len(self.tokens) - 1)][2] if self.tokens else 0
        raise IdlError(f"{self.path}:{line}: {msg}")

    def peek(self):
        return self.tokens[self.i][1] if self.i < len(self.tokens) else None

    def take(self, expected=None):
        if self.i >= len(self.tokens):
            self.error(f"unexpected end of file, expected '{expected}'")
        value = self.tokens[self.i][1]
        if expected is not None and value != expected:
            self.error(f"expected '{expected}', got '{value}'")
        self.i += 1
        return value

    def ident(self):
        kind = self.tokens[self.i][0] if self.i < len(self.tokens) else None
        if kind != "ident":
            self.error(f"expected an identifier, got '{self.peek()}'")
        return self.take()

    def parse(self):
        while self.i < len(self.tokens):
            kind, value, _ = self.tokens[self.i]
            if kind == "include":
                self.file.includes.append(re.search(r'"([^"]+)"', value).group(1))
                self.i += 1
            else:
                self.definition([])
        return self.file

    def definition(self, scope):
        annotations = []
        while self.peek() == "@":
            self.take("@")
            annotations.append(self.ident())
        word = self.peek()
        if word == "module":
            self.take()
            name = self.ident()
            self.take("{")
            while self.peek() != "}":
                self.definition(scope + [name])
            self.take("}")
            self.take(";")
        elif word == "const":
            self.take()
            idl_type = self.ident()
            if idl_type not in PRIMITIVES or idl_type in ("float", "double", "boolean"):
                self.error(f"only integer constants are supported, got '{idl_type}'")
            name = self.ident()
            self.take("=")
            value = int(self.take(), 0)
            const = Const(scope, name, idl_type, value)
            self.model.add_name(scope, name, const, self)
            self.file.items.append(const)
            self.take(";")
        elif word == "struct":
            if "final" not in annotations:
                self.error("every struct must be @final (plain XCDR1, DESIGN.md §3)")
            self.take()
            name = self.ident()
            struct = Struct(scope, name, self.path)
            self.model.add_name(scope, name, struct, self)
            self.take("{")
            while self.peek() != "}":
                struct.members.append(self.member(scope, struct))
            self.take("}")
            self.take(";")
            if not struct.members:
                self.error(f"struct {name} has no members")
            self.file.items.append(struct)
        else:
            self.error(f"unsupported construct '{word}' (the generator knows module, const, struct)")

    def member(self, scope, struct):
        if self.peek() == "@":
            self.error("member annotations are not supported (no @optional, @key in the contract)")
        type_word = self.ident()
        bound = None
        if type_word == "string":
            self.take("<")
            bound = self.dimension(scope)
            self.take(">")
            kind = "string"
            type_name = "string"
        elif type_word in PRIMITIVES:
            kind = "prim"
            type_name = type_word
        elif type_word in ("sequence", "wstring", "long", "short", "unsigned", "any", "map"):
            self.error(f"'{type_word}' is not in the contract's IDL subset (use fixed sizes)")
        else:
            parts = [type_word]
            while self.peek() == "::":
                self.take()
                parts.append(self.ident())
            target = self.model.resolve(scope, parts)
            if not isinstance(target, Struct):
                self.error(f"unknown type '{'::'.join(parts)}'")
            kind = "struct"
            type_name = target.qname
        name = self.ident()
        for other in struct.members:
            if other.name.lower() == name.lower():
                self.error(f"member '{name}' repeats '{other.name}' (IDL is case-insensitive)")
        if self.model.clashes_with_type(scope, name):
            self.error(f"member '{name}' equals a type name case-insensitively; fastddsgen rejects it")
        dims = []
        while self.peek() == "[":
            self.take("[")
            dims.append(self.dimension(scope))
            self.take("]")
        if len(dims) > 1:
            self.error("multi-dimensional arrays are not supported")
        self.take(";")
        return Member(name, kind, type_name, dims, bound)

    def dimension(self, scope):
        word = self.take()
        if re.fullmatch(r"-?(0x[0-9A-Fa-f]+|[0-9]+)", word):
            value = int(word, 0)
        else:
            # Array sizes name their constant fully (omni::msg::MAX_ROTORS):
            # fastddsgen 2.3 copies the name into out-of-namespace definitions.
            parts = [word]
            while self.peek() == "::":
                self.take()
                parts.append(self.ident())
            target = self.model.resolve(scope, parts)
            if not isinstance(target, Const):
                self.error(f"'{'::'.join(parts)}' is not a constant")
            value = target.value
        if value <= 0:
            self.error(f"a size must be positive, got {value}")
        return value


class Model:
    def __init__(self):
        self.names = {}
        self.files = []

    def add_name(self, scope, name, obj, parser):
        key = "::".join(scope + [name]).lower()
        if key in self.names:
            parser.error(f"'{name}' is already defined (IDL identifiers are case-insensitive)")
        self.names[key] = obj

    def resolve(self, scope, parts):
        for depth in range(len(scope), -1, -1):
            key = "::".join(scope[:depth] + parts).lower()
            if key in self.names:
                return self.names[key]
        return None

    def clashes_with_type(self, scope, name):
        return self.resolve(scope, [name]) is not None

    def structs(self):
        return [s for f in self.files for s in f.items if isinstance(s, Struct)]


def cxx_scope(scope):
    return "::".join(scope)


def plain_type(member):
    if member.kind == "prim":
        base = PRIMITIVES[member.type_name]
    elif member.kind == "string":
        base = f"::omni::msg::FixedString<{member.bound}>"
    else:
        base = "::" + member.type_name
    if member.dims:
        return f"std::array<{base}, {member.dims[0]}>"
    return base


def header_path(rel_idl):
    return os.path.splitext(rel_idl)[0] + ".hpp"


def write_if_changed(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if os.path.exists(path):
        with open(path) as f:
            if f.read() == text:
                return
    with open(path, "w") as f:
        f.write(text)


BANNER = "// Generated by cmake/idlgen.py from idl/. Do not edit.\n"


def gen_plain_header(idl):
    guard = "OMNI_GEN_" + re.sub(r"[^A-Za-z0-9]", "_", idl.rel_path).upper()
    out = [BANNER, f"#ifndef {guard}\n#define {guard}\n\n"]
    out.append("#include <array>\n#include <cstdint>\n\n#include \"omni/msg/fixed_string.hpp\"\n")
    for inc in idl.includes:
        out.append(f'#include "{header_path(inc)}"\n')
    out.append("\n")
    for item in idl.items:
        out.append(f"namespace {cxx_scope(item.scope)} {{\n")
        if isinstance(item, Const):
            out.append(f"inline constexpr {PRIMITIVES[item.idl_type]} {item.name} = {item.value};\n")
        else:
            out.append(f"struct {item.name} {{\n")
            out.append(f'  static constexpr const char* kTypeName = "{item.qname}";\n')
            for m in item.members:
                out.append(f"  {plain_type(m)} {m.name}{{}};\n")
            out.append(f"  bool operator==(const {item.name}&) const = default;\n")
            out.append("};\n")
        out.append(f"}}  // namespace {cxx_scope(item.scope)}\n\n")
    out.append(f"#endif  // {guard}\n")
    return "".join(out)


def fast_name(qname):
    # The fastddsgen sources are compiled with the top module renamed
    # (-D<top>=<top>_fastdds) so that the plain structs can keep the IDL's names.
    parts = qname.split("::")
    return "::".join([parts[0] + "_fastdds"] + parts[1:])


def cyc_name(qname):
    return qname.replace("::", "_")


def gen_fastdds(model):
    out = [BANNER, "// Plain struct <-> fastddsgen class, field by field.\n"]
    out.append('#include <cstring>\n\n#include "omni/msg/all.hpp"\n#include "type_ops.hpp"\n\n')
    tops = sorted({s.scope[0] for s in model.structs()})
    for top in tops:
        out.append(f'#pragma push_macro("{top}")\n#define {top} {top}_fastdds\n')
    for f in model.files:
        stem = os.path.splitext(f.rel_path)[0]
        out.append(f'#include "{stem}.h"\n#include "{stem}PubSubTypes.h"\n')
    for top in tops:
        out.append(f'#pragma pop_macro("{top}")\n')
    out.append("\nnamespace omni::bus::fastdds {\nnamespace {\n\n")
    for s in model.structs():
        p, w = "::" + s.qname, fast_name(s.qname)
        out.append(f"[[maybe_unused]] void to_wire(const {p}& p, {w}& w) {{\n")
        for m in s.members:
            out.append("  " + fast_to_wire(m) + "\n")
        out.append("}\n\n")
        out.append(f"[[maybe_unused]] void from_wire(const {w}& w, {p}& p) {{\n")
        for m in s.members:
            out.append("  " + fast_from_wire(m) + "\n")
        out.append("}\n\n")
    out.append("}  // namespace\n\n")
    for s in model.structs():
        p, w = "::" + s.qname, fast_name(s.qname)
        ident = cyc_name(s.qname)
        out.append(f"extern const TypeOps ops_{ident};\n")
        out.append(f"const TypeOps ops_{ident}{{\n")
        out.append(f"    [] {{ return static_cast<eprosima::fastdds::dds::TopicDataType*>(new {w}PubSubType()); }},\n")
        out.append(f"    [](const void* p, void* w) {{ to_wire(*static_cast<const {p}*>(p), *static_cast<{w}*>(w)); }},\n")
        out.append(f"    [](const void* w, void* p) {{ from_wire(*static_cast<const {w}*>(w), *static_cast<{p}*>(p)); }}}};\n\n")
    out.append("}  // namespace omni::bus::fastdds\n")
    return "".join(out)


def fast_to_wire(m):
    if m.kind == "struct":
        if m.dims:
            return f"for (std::size_t i = 0; i < p.{m.name}.size(); ++i) to_wire(p.{m.name}[i], w.{m.name}()[i]);"
        return f"to_wire(p.{m.name}, w.{m.name}());"
    if m.kind == "string":
        if m.dims:
            return f"for (std::size_t i = 0; i < p.{m.name}.size(); ++i) w.{m.name}()[i] = p.{m.name}[i].c_str();"
        return f"w.{m.name}() = p.{m.name}.c_str();"
    return f"w.{m.name}() = p.{m.name};"


def fast_from_wire(m):
    if m.kind == "struct":
        if m.dims:
            return f"for (std::size_t i = 0; i < p.{m.name}.size(); ++i) from_wire(w.{m.name}()[i], p.{m.name}[i]);"
        return f"from_wire(w.{m.name}(), p.{m.name});"
    if m.kind == "string":
        if m.dims:
            return f"for (std::size_t i = 0; i < p.{m.name}.size(); ++i) p.{m.name}[i].assign(w.{m.name}()[i].c_str());"
        return f"p.{m.name}.assign(w.{m.name}().c_str());"
    return f"p.{m.name} = w.{m.name}();"


def gen_cyclone(model):
    out = [BANNER, "// Plain struct <-> idlc C struct, field by field.\n"]
    out.append("#include <algorithm>\n#include <cstring>\n#include <string_view>\n\n")
    out.append('#include "omni/msg/all.hpp"\n#include "type_ops.hpp"\n')
    for f in model.files:
        out.append(f'#include "{os.path.splitext(f.rel_path)[0]}.h"\n')
    out.append("\nnamespace omni::bus::cyclone {\nnamespace {\n\n")
    for s in model.structs():
        p, w = "::" + s.qname, cyc_name(s.qname)
        out.append(f"[[maybe_unused]] void to_wire(const {p}& p, {w}& w) {{\n")
        for m in s.members:
            out.append("  " + cyc_to_wire(m) + "\n")
        out.append("}\n\n")
        out.append(f"[[maybe_unused]] void from_wire(const {w}& w, {p}& p) {{\n")
        for m in s.members:
            out.append("  " + cyc_from_wire(m) + "\n")
        out.append("}\n\n")
    out.append("}  // namespace\n\n")
    for s in model.structs():
        p, w = "::" + s.qname, cyc_name(s.qname)
        out.append(f"extern const TypeOps ops_{w};\n")
        out.append(f"const TypeOps ops_{w}{{\n    &{w}_desc,\n")
        out.append(f"    [](const void* p, void* w) {{ to_wire(*static_cast<const {p}*>(p), *static_cast<{w}*>(w)); }},\n")
        out.append(f"    [](const void* w, void* p) {{ from_wire(*static_cast<const {w}*>(w), *static_cast<{p}*>(p)); }}}};\n\n")
    out.append("}  // namespace omni::bus::cyclone\n")
    return "".join(out)


def cyc_to_wire(m):
    if m.kind == "struct":
        if m.dims:
            return f"for (std::size_t i = 0; i < p.{m.name}.size(); ++i) to_wire(p.{m.name}[i], w.{m.name}[i]);"
        return f"to_wire(p.{m.name}, w.{m.name});"
    if m.kind == "string":
        if m.dims:
            return (f"for (std::size_t i = 0; i < p.{m.name}.size(); ++i) "
                    f"std::memcpy(w.{m.name}[i], p.{m.name}[i].c_str(), {m.bound} + 1);")
        return f"std::memcpy(w.{m.name}, p.{m.name}.c_str(), {m.bound} + 1);"
    if m.dims:
        return f"std::copy(p.{m.name}.begin(), p.{m.name}.end(), w.{m.name});"
    return f"w.{m.name} = p.{m.name};"


def cyc_from_wire(m):
    if m.kind == "struct":
        if m.dims:
            return f"for (std::size_t i = 0; i < p.{m.name}.size(); ++i) from_wire(w.{m.name}[i], p.{m.name}[i]);"
        return f"from_wire(w.{m.name}, p.{m.name});"
    if m.kind == "string":
        view = lambda src: f"std::string_view({src}, strnlen({src}, {m.bound}))"
        if m.dims:
            return (f"for (std::size_t i = 0; i < p.{m.name}.size(); ++i) "
                    f"p.{m.name}[i].assign({view(f'w.{m.name}[i]')});")
        return f"p.{m.name}.assign({view(f'w.{m.name}')});"
    if m.dims:
        return f"std::copy(w.{m.name}, w.{m.name} + {m.dims[0]}, p.{m.name}.begin());"
    return f"p.{m.name} = w.{m.name};"


def gen_type_support_header(model):
    out = [BANNER, "#ifndef OMNI_GEN_TYPE_SUPPORT_HPP\n#define OMNI_GEN_TYPE_SUPPORT_HPP\n\n"]
    out.append('#include "omni/msg/all.hpp"\n#include "omni/bus/type_support.hpp"\n\n')
    out.append("namespace omni::bus {\n")
    for s in model.structs():
        out.append(f"const TypeSupport& type_support(const ::{s.qname}*);\n")
    out.append("}  // namespace omni::bus\n\n")
    names = ", ".join("::" + s.qname for s in model.structs())
    out.append("// Every type of the contract, for typed tests that must cover them all.\n")
    out.append(f"#define OMNI_MSG_ALL_TYPES {names}\n\n#endif\n")
    return "".join(out)


def gen_type_support_cpp(model):
    out = [BANNER, '#include "omni/msg/type_support.hpp"\n\n']
    out.append("namespace omni::bus {\n")
    out.append("namespace fastdds {\nstruct TypeOps;\n")
    for s in model.structs():
        out.append(f"extern const TypeOps ops_{cyc_name(s.qname)};\n")
    out.append("}  // namespace fastdds\nnamespace cyclone {\nstruct TypeOps;\n")
    for s in model.structs():
        out.append(f"extern const TypeOps ops_{cyc_name(s.qname)};\n")
    out.append("}  // namespace cyclone\n\n")
    for s in model.structs():
        n = cyc_name(s.qname)
        out.append(f"const TypeSupport& type_support(const ::{s.qname}*) {{\n")
        out.append(f'  static const TypeSupport support{{"{s.qname}", &fastdds::ops_{n}, &cyclone::ops_{n}}};\n')
        out.append("  return support;\n}\n\n")
    out.append("}  // namespace omni::bus\n")
    return "".join(out)


def gen_test_pattern(model):
    out = [BANNER, "#ifndef OMNI_GEN_TEST_PATTERN_HPP\n#define OMNI_GEN_TEST_PATTERN_HPP\n\n"]
    out.append('#include <cstdint>\n#include <string>\n\n#include "omni/msg/all.hpp"\n\n')
    out.append("// Distinct, non-trivial values in every field (fractions, negatives, high bits),\n")
    out.append("// so a swapped, truncated or dropped field shows in an equality test.\n")
    out.append("namespace omni::msg::test {\n\n")
    for s in model.structs():
        out.append(f"inline void fill_pattern(::{s.qname}& m, std::uint32_t seed);\n")
    out.append("\n")
    for s in model.structs():
        out.append(f"inline void fill_pattern(::{s.qname}& m, std::uint32_t seed) {{\n")
        for idx, m in enumerate(s.members):
            out.append(pattern_member(m, idx))
        out.append("}\n\n")
    out.append("}  // namespace omni::msg::test\n\n#endif\n")
    return "".join(out)


def pattern_value(m, idx, elem):
    k = f"(seed * 131u + {idx * 17 + 3}u + {elem})"
    t = m.type_name
    if t == "boolean":
        return f"((({k}) & 1u) != 0)"
    if t in ("float", "double"):
        return f"static_cast<{PRIMITIVES[t]}>(-1.0e3 + ({k}) * 0.3125)"
    if t in ("int64", "uint64"):
        return f"static_cast<{PRIMITIVES[t]}>(0x8000000000000000ull | ({k}))"
    if t == "char":
        return f"static_cast<char>('a' + ({k}) % 26u)"
    return f"static_cast<{PRIMITIVES[t]}>({k} * 2654435761u)"


def pattern_member(m, idx):
    n = m.dims[0] if m.dims else None
    target = f"m.{m.name}[i]" if n else f"m.{m.name}"
    elem = "i" if n else "0u"
    if m.kind == "struct":
        body = f"fill_pattern({target}, seed * 7u + {idx}u + static_cast<std::uint32_t>({elem}));"
    elif m.kind == "string":
        body = (f"{target}.assign(std::string(\"{m.name}-\") + std::to_string(seed) + "
                f"\"-\" + std::to_string({elem}));")
    else:
        body = f"{target} = {pattern_value(m, idx, elem)};"
    if n:
        return f"  for (std::uint32_t i = 0; i < {n}u; ++i) {body}\n"
    return f"  {body}\n"


def gen_fields(model):
    out = [BANNER, "#ifndef OMNI_GEN_FIELDS_HPP\n#define OMNI_GEN_FIELDS_HPP\n\n"]
    out.append('#include <string_view>\n\n#include "omni/msg/all.hpp"\n\n')
    out.append("// Every leaf field of a message in IDL order, as visit(\"name\", value): arrays by\n")
    out.append("// element (\"name[i]\" is left to the visitor, which gets the index), nested structs\n")
    out.append("// with their member name as a prefix. Recorders and tools use it to stay generic.\n")
    out.append("namespace omni::msg {\n\n")
    out.append("// The visitor is called as v(prefix, name, index, value); index is -1 for scalars.\n")
    for s in model.structs():
        out.append(f"template <class V>\nvoid visit_fields(const ::{s.qname}& m, std::string_view prefix, V&& v);\n")
    out.append("\n")
    for s in model.structs():
        out.append(f"template <class V>\nvoid visit_fields(const ::{s.qname}& m, std::string_view prefix, V&& v) {{\n")
        if not s.members:
            out.append("  (void)m;\n  (void)prefix;\n  (void)v;\n")
        for m in s.members:
            n = m.dims[0] if m.dims else None
            if m.kind == "struct":
                if n:
                    out.append(f"  for (int i = 0; i < {n}; ++i) visit_fields(m.{m.name}[i], \"{m.name}.\", v);\n")
                else:
                    out.append(f"  visit_fields(m.{m.name}, \"{m.name}.\", v);\n")
            elif n:
                out.append(f"  for (int i = 0; i < {n}; ++i) v(prefix, \"{m.name}\", i, m.{m.name}[i]);\n")
            else:
                out.append(f"  v(prefix, \"{m.name}\", -1, m.{m.name});\n")
        out.append("}\n\n")
    out.append("}  // namespace omni::msg\n\n#endif\n")
    return "".join(out)


def gen_all(model):
    out = [BANNER, "#ifndef OMNI_GEN_ALL_HPP\n#define OMNI_GEN_ALL_HPP\n\n"]
    for f in model.files:
        out.append(f'#include "{header_path(f.rel_path)}"\n')
    out.append("\n#endif\n")
    return "".join(out)


def gen_schema(digest, salt):
    short = digest[:16]
    return (BANNER + '#include "omni/msg/schema.hpp"\n\n'
            "// Kept alone in its translation unit: a test links a drifted copy in its place.\n"
            f"const char* omni::msg::schema_hash() {{ return \"{short}\"; }}\n"
            + (f"// salted with '{salt}' to emulate a build from another IDL\n" if salt else ""))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--idl-root", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--salt", default="", help="changes the schema hash (drift tests only)")
    ap.add_argument("--schema-only", action="store_true")
    ap.add_argument("files", nargs="+", help="IDL files relative to --idl-root")
    args = ap.parse_args()

    model = Model()
    hasher = hashlib.sha256()
    parsed = {}
    sources = {}  # the bytes read, which the schema hash is taken over

    def load(rel):
        if rel in parsed:
            return
        path = os.path.join(args.idl_root, rel)
        with open(path, "rb") as f:
            sources[rel] = f.read()
        tokens = tokenize(strip_comments(sources[rel].decode()), rel)
        includes = [re.search(r'"([^"]+)"', v).group(1) for k, v, _ in tokens if k == "include"]
        for inc in includes:
            load(inc)
        parsed[rel] = Parser(model, rel, tokens).parse()
        model.files.append(parsed[rel])

    try:
        for rel in sorted(args.files):
            load(rel)
    except (IdlError, OSError) as e:
        print(f"idlgen: error: {e}", file=sys.stderr)
        return 1

    for rel in sorted(sources):
        hasher.update(rel.encode() + b"\0" + sources[rel] + b"\0")
    hasher.update(args.salt.encode())
    write_if_changed(os.path.join(args.out, "schema", "schema_hash.cpp"),
                     gen_schema(hasher.hexdigest(), args.salt))
    if args.schema_only:
        return 0

    types = os.path.join(args.out, "types")
    for f in model.files:
        write_if_changed(os.path.join(types, header_path(f.rel_path)), gen_plain_header(f))
    write_if_changed(os.path.join(types, "omni", "msg", "all.hpp"), gen_all(model))
    write_if_changed(os.path.join(types, "omni", "msg", "type_support.hpp"), gen_type_support_header(model))
    write_if_changed(os.path.join(types, "omni", "msg", "test_pattern.hpp"), gen_test_pattern(model))
    write_if_changed(os.path.join(types, "omni", "msg", "fields.hpp"), gen_fields(model))
    glue = os.path.join(args.out, "glue")
    write_if_changed(os.path.join(glue, "type_support.cpp"), gen_type_support_cpp(model))
    write_if_changed(os.path.join(glue, "fastdds_convert.cpp"), gen_fastdds(model))
    write_if_changed(os.path.join(glue, "cyclone_convert.cpp"), gen_cyclone(model))
    return 0


if __name__ == "__main__":
    sys.exit(main())
