path: .
kpt_shape: [4, 3]
names:
  0: tag36h11_1
  1: tag36h11_2
  2: tag36h11_3
  3: tag36h11_4
  4: tag36h11_5
  5: tag36h11_6
  6: tag36h11_7
  7: tag36h11_8
ids: [1, 2, 3, 4, 5, 6, 7, 8]
