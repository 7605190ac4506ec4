%YAML:1.0
 L:0
r---
,