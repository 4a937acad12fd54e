farm: [unclosed
