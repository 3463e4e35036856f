//! Product-integration weights (placeholder: filled in by the kernel work).
