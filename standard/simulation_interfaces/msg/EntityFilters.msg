# Which entities a query is about; every filter given applies.

string filter                # a regular expression the names match; empty: every name
EntityCategory[] categories  # any of these categories; empty: any category
TagsFilter tags              # by tags; no tags: any
Bounds bounds                # overlapping these bounds; TYPE_EMPTY: anywhere
