# Cross-module and integration tests, and the support code (references in higher precision) tests share.
add_subdirectory(support)
