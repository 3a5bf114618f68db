//! Buffers reused step after step: once every buffer of the hot path has
//! its size, a step allocates nothing (the allocation test holds it).

/// Replaces `values` with `items`, keeping its allocation.
pub fn refill<T>(values: &mut Vec<T>, items: impl IntoIterator<Item = T>) {
    values.clear();
    values.extend(items);
}

/// The mean of `values` (NaN for none).
pub fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len() as f64
}
