# class = marker family (class-agnostic in the id); corners TL TR BR BL
nc: 4
names: ['tag36h11', 'tag25h9', 'tag16h5', 'tagStandard41h12']
kpt_shape: [4, 3]
