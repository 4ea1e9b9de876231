"""Late fusion of the vision and audio answers: p_f = softmax(w_a * p_a + w_v * p_v) (SPEC 3)."""
