D&a [*a, *a]
