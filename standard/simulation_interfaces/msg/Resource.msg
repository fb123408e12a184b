# What to spawn: a file by its URI, or, where uri is empty, the file's content itself.

string uri
string resource_string
