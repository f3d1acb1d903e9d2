blocks: &a [*a]
