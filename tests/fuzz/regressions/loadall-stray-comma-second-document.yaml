seed: 1
---
,
