# SQLite plumbing shared by the session and database stores (and the annotation layer): RAII handles,
# the defensive configuration for untrusted files, header checks. SQLite stays inside the modules
# that store files (DESIGN.md); this module's headers are included only by their .cpp files.
haptoscope_module(storage DEPS haptoscope_common SQLite::SQLite3)
