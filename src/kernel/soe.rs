//! Sum-of-exponentials approximation of the kernel tail (placeholder).
