cases: &c {soft: *c}
reference_case: soft
