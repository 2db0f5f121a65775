#!/usr/bin/python3
"""The ROS 2 messages (dds/ros2/msg/*.msg) against the ROS 2 naming IDL.

usage: test_ros2_msgs.py IDL MSG_DIR

IDL is the ROS 2 naming IDL that dds/CMakeLists.txt makes
(BUILD/dds/idl/hugbench_msgs.idl), or the template dds/idl/hugbench.idl.in
itself, expanded here with the ROS 2 values dds/CMakeLists.txt gives it.
MSG_DIR holds the .msg files (dds/ros2/msg).

Checks, as rosidl and rmw_cyclonedds_cpp would need them to agree:
  - every struct is in module hugbench_msgs::msg::dds_, its name ends with
    "_" and it is @final;
  - the structs (without the "_") and the .msg files are the same set;
  - each struct and its .msg have the same fields in the same order, with
    the ROS 2 type rosidl maps to the IDL type (double <-> float64, ...);
  - the field names are valid ROS 2 field names.
Exit status: 0 in step, 1 a difference (each one printed), 2 bad input.
Standard library only.
"""
import difflib
import os
import re
import sys

# .msg type -> the IDL type rosidl generates for it
MSG_TO_IDL = {
    "bool": "boolean",
    "byte": "octet",
    "char": "uint8",
    "float32": "float",
    "float64": "double",
    "int8": "int8",
    "uint8": "uint8",
    "int16": "int16",
    "uint16": "uint16",
    "int32": "int32",
    "uint32": "uint32",
    "int64": "int64",
    "uint64": "uint64",
    "string": "string",
    "wstring": "wstring",
}
# IDL spellings of the same types -> the one rosidl writes
IDL_ALIASES = {
    "short": "int16",
    "unsigned short": "uint16",
    "long": "int32",
    "unsigned long": "uint32",
    "long long": "int64",
    "unsigned long long": "uint64",
    "int8_t": "int8",
    "uint8_t": "uint8",
}
MODULE_PATH = ["hugbench_msgs", "msg", "dds_"]
FIELD_NAME = re.compile(r"^(?!.*__)(?!.*_$)[a-z][a-z0-9_]*$")  # rosidl's rule
TYPE_NAME = re.compile(r"^[A-Z][A-Za-z0-9]*$")


class BadInput(Exception):
    pass


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def expand_template(path):
    """The template with the values dds/CMakeLists.txt sets before its
    configure_file() to hugbench_msgs.idl (configure_file @ONLY)."""
    cml = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(path))), "CMakeLists.txt")
    try:
        lines = open(cml, encoding="utf-8").read().splitlines()
    except OSError as e:
        raise BadInput(f"{cml}: {e.strerror} (needed to expand the template)")
    values, chosen = {}, None
    for line in lines:
        m = re.match(r'\s*set\((\w+)\s+"([^"]*)"\)', line)
        if m:
            values[m.group(1)] = m.group(2)
        elif re.match(r"\s*configure_file\(.*hugbench_msgs\.idl", line):
            chosen = dict(values)
    if chosen is None:
        raise BadInput(f"{cml}: no configure_file() making hugbench_msgs.idl")
    text = open(path, encoding="utf-8").read()

    def sub(m):
        if m.group(1) not in chosen:
            raise BadInput(f"{path}: @{m.group(1)}@ is not set in {cml}")
        return chosen[m.group(1)]

    return re.sub(r"@(\w+)@", sub, text)


def parse_idl(path):
    """[(module path, name, [annotations], [(type, field)])] in file order."""
    if path.endswith(".in"):
        text = expand_template(path)
    else:
        try:
            text = open(path, encoding="utf-8").read()
        except OSError as e:
            raise BadInput(f"{path}: {e.strerror}")
    toks = re.findall(r"@\w+(?:\([^)]*\))?|[A-Za-z_]\w*|\d+|[{}();,<>\[\]:=]|\S",
                      strip_comments(text))
    structs, stack, notes, i = [], [], [], 0
    while i < len(toks):
        t = toks[i]
        if t.startswith("@"):
            notes.append(t[1:])
            i += 1
        elif t == "module":
            if i + 2 >= len(toks) or toks[i + 2] != "{":
                raise BadInput(f"{path}: a module without a body")
            stack.append(toks[i + 1])
            i += 3
        elif t == "}" and stack:
            stack.pop()
            i += 1
            if i < len(toks) and toks[i] == ";":
                i += 1
        elif t == "struct":
            name = toks[i + 1] if i + 1 < len(toks) else ""
            if i + 2 >= len(toks) or toks[i + 2] != "{":
                raise BadInput(f"{path}: struct {name}: a forward declaration or an "
                               "inheritance this test does not read")
            i += 3
            fields = []
            while i < len(toks) and toks[i] != "}":
                j = i
                while j < len(toks) and toks[j] != ";":
                    j += 1
                decl = toks[i:j]
                i = j + 1
                if any(x.startswith("@") for x in decl):
                    raise BadInput(f"{path}: struct {name}: member annotations "
                                   f"({' '.join(decl)}) are not read by this test")
                if any(x in ("<", "[") for x in decl):
                    raise BadInput(f"{path}: struct {name}: sequences and arrays "
                                   f"({' '.join(decl)}) are not read by this test")
                # type words, then name {, name}
                k = 0
                while k + 1 < len(decl) and decl[k + 1] != ",":
                    k += 1
                typ = " ".join(decl[:k])
                names = [x for x in decl[k:] if x != ","]
                if not typ or not names:
                    raise BadInput(f"{path}: struct {name}: cannot read '{' '.join(decl)}'")
                typ = IDL_ALIASES.get(typ, typ)
                fields += [(typ, n) for n in names]
            if i >= len(toks):
                raise BadInput(f"{path}: struct {name} is not closed")
            i += 1  # }
            if i < len(toks) and toks[i] == ";":
                i += 1
            structs.append((list(stack), name, notes, fields))
            notes = []
        elif t == ";":
            i += 1
        else:
            raise BadInput(f"{path}: '{t}' where a module or a struct was expected "
                           "(this test reads modules and structs only)")
    if stack:
        raise BadInput(f"{path}: module {'::'.join(stack)} is not closed")
    return structs


def parse_msg(path):
    """[(type, field)] of a .msg file (fields only: no constants, defaults,
    arrays or nested types, none of which the IDL has)."""
    fields = []
    for n, line in enumerate(open(path, encoding="utf-8"), 1):
        body = line.split("#", 1)[0].strip()
        if not body:
            continue
        parts = body.split()
        if len(parts) != 2 or "=" in body:
            raise BadInput(f"{path}:{n}: '{body}': only 'TYPE NAME' lines are read by this test")
        typ, name = parts
        if typ not in MSG_TO_IDL:
            raise BadInput(f"{path}:{n}: type '{typ}' is not a primitive type this test maps")
        fields.append((typ, name))
    return fields


def check(idl_path, msg_dir):
    errors = []
    structs = parse_idl(idl_path)
    if not structs:
        raise BadInput(f"{idl_path}: no struct")
    try:
        msg_files = sorted(f for f in os.listdir(msg_dir) if f.endswith(".msg"))
    except OSError as e:
        raise BadInput(f"{msg_dir}: {e.strerror}")
    msgs = {f[:-4]: os.path.join(msg_dir, f) for f in msg_files}

    idl_types = {}
    for mod, name, notes, fields in structs:
        where = f"{idl_path}: {'::'.join(mod + [name])}"
        if mod != MODULE_PATH:
            errors.append(f"{where}: not in module {'::'.join(MODULE_PATH)}")
        if not name.endswith("_"):
            errors.append(f"{where}: the name does not end with '_' (rosidl's DDS name)")
        ext = [re.sub(r"^extensibility\((\w+)\)$", lambda m: m.group(1).lower(), a)
               for a in notes]
        ext = [a for a in ext if a in ("final", "appendable", "mutable")]
        if ext != ["final"]:
            have = "@" + ", @".join(ext) if ext else "no extensibility annotation"
            errors.append(f"{where}: {have}; rosidl's types are @final")
        base = name[:-1] if name.endswith("_") else name
        if base in idl_types:
            errors.append(f"{where}: a second struct {name}")
        idl_types[base] = (where, fields)

    for base in sorted(set(idl_types) - set(msgs)):
        errors.append(f"{idl_types[base][0]}: no {base}.msg in {msg_dir}")
    for base in sorted(set(msgs) - set(idl_types)):
        errors.append(f"{msgs[base]}: no struct {base}_ in {idl_path}")

    for base in sorted(set(idl_types) & set(msgs)):
        where, ifields = idl_types[base]
        mpath = msgs[base]
        if not TYPE_NAME.match(base):
            errors.append(f"{mpath}: '{base}' is not a valid ROS 2 message name")
        mfields = parse_msg(mpath)
        for typ, name in mfields:
            if not FIELD_NAME.match(name):
                errors.append(f"{mpath}: field '{name}' is not a valid ROS 2 field name")
        # the field names in order (insertions and removals named once),
        # then the types of the fields both have at the same place
        sm = difflib.SequenceMatcher(None, [f[1] for f in ifields], [f[1] for f in mfields],
                                     autojunk=False)
        for op, i1, i2, j1, j2 in sm.get_opcodes():
            if op == "equal":
                for ifl, mfl in zip(ifields[i1:i2], mfields[j1:j2]):
                    if MSG_TO_IDL[mfl[0]] != ifl[0]:
                        errors.append(f"{mpath}: field '{mfl[1]}' is {mfl[0]} (IDL "
                                      f"{MSG_TO_IDL[mfl[0]]}), the IDL has {ifl[0]}")
                continue
            inames, mnames = {f[1] for f in ifields}, {f[1] for f in mfields}
            for (a, b, fl, other, here, there) in (
                    (i1, i2, ifields, mnames, where, mpath),
                    (j1, j2, mfields, inames, mpath, "the IDL")):
                for k in range(a, b):
                    t, n = fl[k]
                    errors.append(f"{here}: field {k + 1}: '{t} {n}' "
                                  + (f"is at another place in {there}" if n in other
                                     else f"is not in {there}"))
    return errors, len(idl_types)


def run(argv, check, name, usage, what):
    """The command line of a checker: check(IDL, DIR) -> (errors, count);
    prints the differences, or that `count what` are in step."""
    if len(argv) != 3:
        print(usage, file=sys.stderr)
        return 2
    try:
        errors, n = check(argv[1], argv[2])
    except BadInput as e:
        print(f"{name}: {e}", file=sys.stderr)
        return 2
    for e in errors:
        print(e)
    if errors:
        print(f"{name}: {len(errors)} difference(s)")
        return 1
    print(f"{name}: {n} {what} in step ({argv[1]}, {argv[2]})")
    return 0


def main(argv):
    return run(argv, check, "test_ros2_msgs", __doc__.strip().splitlines()[2], "types")


if __name__ == "__main__":
    sys.exit(main(sys.argv))
