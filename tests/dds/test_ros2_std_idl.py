#!/usr/bin/python3
"""The standard ROS 2 message IDL (dds/idl/ros2_std.idl) against the ROS 2
message definitions it is written from (tests/dds/ros2_std_msgs/PKG/msg/*.msg,
copies of ros2/common_interfaces and ros2/rcl_interfaces).

usage: test_ros2_std_idl.py IDL MSG_ROOT

Checks, as rmw_cyclonedds_cpp needs them to agree on the wire:
  - each .msg PKG/msg/NAME.msg has a struct PKG::msg::dds_::NAME_, @final,
    and the IDL has no other struct;
  - the same fields in the same order, each with the IDL type rosidl maps
    its type to: float64 -> double, int8 -> int8, string -> string,
    float64[9] -> double NAME[9], PKG/Type (or Type of the same package)
    -> PKG::msg::dds_::Type_;
  - each constant of the .msg (TYPE NAME = VALUE) is a const of the same
    type and value in module PKG::msg::NAME_Constants, and there are no
    others.
Exit status: 0 in step, 1 a difference (each one printed), 2 bad input.
Standard library only.
"""
import os
import re
import sys

from test_ros2_msgs import MSG_TO_IDL, BadInput, run  # beside this file

PRIM = MSG_TO_IDL  # .msg primitive type -> the IDL type rosidl generates


def tokens(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    return re.findall(r"@\w+|::|-?\d+(?:\.\d+)?|[A-Za-z_]\w*|[{}();,\[\]=]", text)


def parse_idl(path):
    """structs {scoped name: (annotations, [(type, name, array or None)])},
    consts {module path: {name: (type, value)}}; a field's type is scoped
    (A::B::C) as written, or resolved against the struct's module."""
    try:
        toks = tokens(open(path, encoding="utf-8").read())
    except OSError as e:
        raise BadInput(f"{path}: {e.strerror}")
    structs, consts, stack, notes, i = {}, {}, [], [], 0
    def need(k, what):
        if i + k >= len(toks):
            raise BadInput(f"{path}: the file ends in {what}")
    while i < len(toks):
        t = toks[i]
        if t.startswith("@"):
            notes.append(t[1:])
            i += 1
        elif t == "module":
            need(2, "a module")
            stack.append(toks[i + 1])
            i += 3
        elif t == "}" and stack:
            stack.pop()
            i += 2 if i + 1 < len(toks) and toks[i + 1] == ";" else 1
        elif t == "const":
            need(5, "a const")
            typ, name, eq, val = toks[i + 1:i + 5]
            if eq != "=":
                raise BadInput(f"{path}: const {name}: no '='")
            consts.setdefault("::".join(stack), {})[name] = (typ, val)
            i += 6
        elif t == "struct":
            need(2, "a struct")
            name = toks[i + 1]
            i += 3
            fields = []
            while i < len(toks) and toks[i] != "}":
                j = i
                while j < len(toks) and toks[j] != ";":
                    j += 1
                decl = toks[i:j]
                i = j + 1
                k = 0  # the type: words and ::
                while k + 1 < len(decl) and (decl[k + 1] == "::" or decl[k] == "::"):
                    k += 1
                typ = "".join(decl[:k + 1])
                rest = decl[k + 1:]
                for part in " ".join(rest).split(","):
                    p = part.split()
                    if not p:
                        continue
                    arr = None
                    if len(p) == 4 and p[1] == "[" and p[3] == "]":
                        arr = int(p[2])
                    elif len(p) != 1:
                        raise BadInput(f"{path}: struct {name}: cannot read '{part.strip()}'")
                    t2 = typ
                    if t2 not in PRIM.values() and "::" not in t2:
                        t2 = "::".join(stack + [t2])  # a type of the same module
                    fields.append((t2, p[0], arr))
            i += 2 if i + 1 < len(toks) and toks[i + 1] == ";" else 1
            structs["::".join(stack + [name])] = (notes, fields)
            notes = []
        elif t == ";":
            i += 1
        else:
            raise BadInput(f"{path}: '{t}' where a module, a const or a struct was expected")
    return structs, consts


def parse_msg(path, pkg):
    """[(idl type, name, array or None)], {name: (idl type, value)}"""
    fields, consts = [], {}
    for n, line in enumerate(open(path, encoding="utf-8"), 1):
        body = line.split("#", 1)[0].strip()
        if not body:
            continue
        m = re.match(r"^([\w/]+)(?:\[(\d+)\])?\s+(\w+)\s*(=\s*(.+)|.*)$", body)
        if not m:
            raise BadInput(f"{path}:{n}: cannot read '{body}'")
        typ, arr, name, is_const, value = m.group(1), m.group(2), m.group(3), m.group(4), m.group(5)
        if typ in PRIM:
            idl = PRIM[typ]
        else:
            p, _, t = typ.rpartition("/")
            idl = f"{p or pkg}::msg::dds_::{t}_"
        if is_const and is_const.startswith("="):
            consts[name] = (idl, value.strip())
        else:  # a field, perhaps with a default value (not on the wire)
            fields.append((idl, name, int(arr) if arr else None))
    return fields, consts


def check(idl, root):
    structs, consts = parse_idl(idl)
    errors, seen = [], set()
    msgs = []
    for pkg in sorted(os.listdir(root)):
        d = os.path.join(root, pkg, "msg")
        if os.path.isdir(d):
            msgs += [(pkg, f[:-4], os.path.join(d, f)) for f in sorted(os.listdir(d)) if f.endswith(".msg")]
    if not msgs:
        raise BadInput(f"{root}: no PKG/msg/*.msg")
    for pkg, name, path in msgs:
        want = f"{pkg}::msg::dds_::{name}_"
        seen.add(want)
        mfields, mconsts = parse_msg(path, pkg)
        if want not in structs:
            errors.append(f"{idl}: no struct {want} ({path})")
            continue
        notes, ifields = structs[want]
        if "final" not in notes:
            errors.append(f"{idl}: {want} is not @final")
        for k in range(max(len(mfields), len(ifields))):
            a = mfields[k] if k < len(mfields) else None
            b = ifields[k] if k < len(ifields) else None
            if a != b:
                errors.append(f"{want}: field {k + 1}: {path} gives {a}, the IDL {b}")
        cmod = f"{pkg}::msg::{name}_Constants"
        iconsts = consts.get(cmod, {})
        for c in sorted(set(mconsts) | set(iconsts)):
            if mconsts.get(c) != iconsts.get(c):
                errors.append(f"{cmod}::{c}: {path} gives {mconsts.get(c)}, the IDL {iconsts.get(c)}")
    for s in sorted(set(structs) - seen):
        errors.append(f"{idl}: struct {s} has no .msg in {root}")
    return errors, len(msgs)


def main(argv):
    return run(argv, check, "test_ros2_std_idl", __doc__.strip().splitlines()[4], "messages")


if __name__ == "__main__":
    sys.exit(main(sys.argv))
