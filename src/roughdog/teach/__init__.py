"""The teaching page: a local web page where a person gives HAL its advice (paper Figs. 12-13)."""
