"""Question kinds: each function of Tables 2-4 defined once, in a module of its own.

A kind is about the knowledge (the boards its questions denote, whether they show
anything, the moves a belief in it adds) and about the dialog (when it is asked, what its
answer moves, how it is said, how it is shown in pictures, in the tree and in the
knowledge summary). So it lives beside `knowledge/` and `dialog/`, in neither: both call
the registry (`registry.kind_of`) instead of telling the functions apart themselves. A
kind module reads only what lies below both (`schema`, the geometry, closures and board
variations of `knowledge/`, the sentence words here), never `denotation`, `actions` or
`nl`, so nothing here imports what imports it. A new kind is one module and its line in
the registry. Pure like the core: no I/O, clock or randomness.
"""
