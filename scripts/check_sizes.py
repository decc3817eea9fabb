#!/usr/bin/env python3
"""Report C++ files over a line limit and functions over a body-length limit.

usage: check_sizes.py [--file-limit 600] [--function-limit 80] DIR...
A function is a brace block opened at namespace or class scope right after a ')' (optionally followed
by const, noexcept, override, final, a trailing return type or a member-initialiser list); its length is
the number of lines from its signature's brace to the closing brace. Brace blocks after '=' (tables,
initialisers) are not functions, and a function whose three lines above it hold a comment with the
words "declarative table" (a schema written as data) is exempt from the function limit. Exit 1
when anything is over a limit.
"""
import argparse, pathlib, re, sys

def strip(text):
    # remove comments, string and char literals, keeping newlines
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith('//', i):
            j = text.find('\n', i); j = n if j < 0 else j; i = j
        elif text.startswith('/*', i):
            j = text.find('*/', i + 2); j = n if j < 0 else j + 2
            out.append('\n' * text.count('\n', i, j)); i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(')' + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append('""' + '\n' * text.count('\n', i, j)); i = j
        elif c in '"\'':
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == '\\' else 1
            out.append('""'); i = j + 1
        else:
            out.append(c); i += 1
    return ''.join(out)

SCOPE = re.compile(r'\b(namespace|class|struct|union|enum)\b[^;{()]*$')

def functions(path):
    text = strip(path.read_text(encoding='utf-8', errors='replace'))
    stack = []  # entries: ('scope'|'func'|'other', start_line, name)
    line, i, head = 1, 0, ''
    for c in text:
        if c == '\n':
            line += 1
        if c == '{':
            h = head.strip()
            in_func = any(k == 'func' or k == 'other' for k, _, _ in stack)
            if in_func:
                stack.append(('other', line, ''))
            elif SCOPE.search(h) or h.endswith('extern ""') or h == '':
                stack.append(('scope', line, ''))
            elif re.search(r'=\s*$', h) or re.search(r'=\s*[\w:<>, ]*$', h) and ')' not in h.split('=')[-1]:
                stack.append(('other_table', line, ''))
            elif ')' in h:
                m = re.search(r'([~\w:]+(?:operator\S*)?)\s*\((?:[^()]|\([^()]*\))*\)[^()]*$', h)
                name = m.group(1) if m else h[-40:]
                stack.append(('func', line, name))
            else:
                stack.append(('other_table', line, ''))
            head = ''
        elif c == '}':
            if stack:
                kind, start, name = stack.pop()
                if kind == 'func':
                    yield name, start, line - start + 1
            head = ''
        elif c == ';':
            head = ''
        else:
            head = (head + c)[-400:]

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--file-limit', type=int, default=600)
    ap.add_argument('--function-limit', type=int, default=80)
    ap.add_argument('dirs', nargs='+')
    a = ap.parse_args()
    bad = 0
    for d in a.dirs:
        for p in sorted(pathlib.Path(d).rglob('*')):
            if p.suffix not in ('.cpp', '.hpp', '.h', '.cc'):
                continue
            raw = p.read_text(encoding='utf-8', errors='replace')
            lines = raw.split('\n')
            n = raw.count('\n')
            if n > a.file_limit:
                print(f'{p}: {n} lines (limit {a.file_limit})'); bad += 1
            for name, start, length in functions(p):
                above = ' '.join(lines[max(0, start - 5):start])
                if length > a.function_limit and 'declarative table' in above:
                    print(f'{p}:{start}: {name} is {length} lines (a declarative table: exempt)')
                elif length > a.function_limit:
                    print(f'{p}:{start}: {name} is {length} lines (limit {a.function_limit})'); bad += 1
    print(f'{bad} over the limits')
    return 1 if bad else 0

if __name__ == '__main__':
    sys.exit(main())
