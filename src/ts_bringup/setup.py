from glob import glob

from setuptools import find_packages, setup

package_name = 'ts_bringup'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/launch', glob('launch/*.sh')),
        ('share/' + package_name + '/config', glob('config/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ts-imitation maintainers',
    maintainer_email='maintainers@ts-imitation.invalid',
    description='Launch scripts, bag play/record and reports for task-space selection.',
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'bag_play = ts_bringup.bag_play_node:main',
            'bag_record = ts_bringup.bag_record_node:main',
            'ts_graph_wait = ts_bringup.graph_wait_node:main',
            'report = ts_bringup.report:main',
            'bag_add_boundaries = ts_bringup.bag_boundaries:main',
        ],
    },
)
