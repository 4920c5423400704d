"""Mutations of a parsed JSON or YAML document, for the loaders' fuzz tests (issue 13): every
node of the tree, and a copy with one of them dropped, replaced or duplicated."""

import copy


def nodes_of(tree, prefix=()):
    """Every (path, value) in a parsed tree, the root included."""
    yield prefix, tree
    if isinstance(tree, dict):
        for key, value in tree.items():
            yield from nodes_of(value, (*prefix, key))
    elif isinstance(tree, list):
        for index, value in enumerate(tree):
            yield from nodes_of(value, (*prefix, index))


def mutate(tree, path, action, value):
    """A copy of ``tree`` with the node at ``path`` dropped, replaced (by ``value``), or
    duplicated."""
    tree = copy.deepcopy(tree)
    if not path:
        return value if action == "replace" else tree
    parent = tree
    for step in path[:-1]:
        parent = parent[step]
    last = path[-1]
    if action == "drop":
        del parent[last]
    elif action == "replace":
        parent[last] = value
    elif isinstance(parent, list):
        parent.insert(last, parent[last])
    else:
        parent[f"{last}_copy"] = parent[last]
    return tree
