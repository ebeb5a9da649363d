a: &a [x, x]
b: [*a, *a]
width: {x: 1}
---
c: 2
